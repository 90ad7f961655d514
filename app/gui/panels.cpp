#include "app/gui/panels.h"

#include "app/gui/panel_layout.h"

#include "app/gui/library_panel.h"
#include "app/gui/text_field.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace fs::gui {

namespace {

const ImVec4 kErrorColor(1.0f, 0.45f, 0.40f, 1.0f);
const ImVec4 kWarnColor(0.98f, 0.78f, 0.35f, 1.0f);
const ImVec4 kOkColor(0.50f, 0.85f, 0.55f, 1.0f);

}  // namespace

void row(const char* label, const char* fmt, ...) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextDisabled("%s", label);
    ImGui::TableSetColumnIndex(1);
    va_list args;
    va_start(args, fmt);
    ImGui::TextWrappedV(fmt, args);
    va_end(args);
}

namespace {

std::string join(const std::vector<std::string>& v, size_t max_items) {
    std::string s;
    for (size_t i = 0; i < v.size() && i < max_items; ++i) s += (i ? ", " : "") + v[i];
    if (v.size() > max_items) s += ", ... (" + std::to_string(v.size() - max_items) + " more)";
    return s;
}

void clip_info(const LoadedClip& c) {
    if (!ImGui::BeginTable("info", 2, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) return;
    ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed, 92.0f);
    ImGui::TableSetupColumn("v", ImGuiTableColumnFlags_WidthStretch);
    row("Name", "%s", c.name.c_str());
    row("Frames", "%d @ %.4g fps (%.2f s)", c.source_frames, c.source_fps,
        c.source_frames > 1 ? (c.source_frames - 1) / c.source_fps : 0.0);
    row("Skeleton", "%d joints, %d channels", c.source_joints, c.source_channels);
    row("Rig", "%s", c.mapping.rig.c_str());
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextDisabled("Mapping");
    ImGui::TableSetColumnIndex(1);
    if (c.mapping.complete()) {
        ImGui::TextColored(kOkColor, "complete (21/21)");
    } else {
        ImGui::PushStyleColor(ImGuiCol_Text, kWarnColor);
        ImGui::TextWrapped("%d/21, missing: %s", kCanonicalJoints - static_cast<int>(c.mapping.missing.size()),
                           join(c.mapping.missing, 8).c_str());
        ImGui::PopStyleColor();
    }
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextDisabled("Unmapped");
    ImGui::TableSetColumnIndex(1);
    if (c.mapping.unmapped.empty()) {
        ImGui::TextUnformatted("none");
    } else {
        ImGui::Text("%zu joint%s kept", c.mapping.unmapped.size(), c.mapping.unmapped.size() == 1 ? "" : "s");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", join(c.mapping.unmapped, 40).c_str());
    }
    row("Up axis", "%s", up_axis_name(c.units).c_str());
    row("Units", "%s (%.4g m/unit)", c.units.unit.c_str(), c.units.metres_per_unit);
    if (c.canonical) {
        row("Shown as", "canonical, %d frames @ %.0f fps", c.display.num_frames, c.display.fps);
    } else {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextDisabled("Shown as");
        ImGui::TableSetColumnIndex(1);
        ImGui::TextColored(kWarnColor, "raw FK, %d frames @ %.4g fps", c.display.num_frames, c.display.fps);
        if (ImGui::IsItemHovered()) {
            ImGui::BeginTooltip();
            ImGui::PushTextWrapPos(480.0f);
            ImGui::TextUnformatted(c.canonical_error.c_str());
            ImGui::PopTextWrapPos();
            ImGui::EndTooltip();
        }
        ImGui::TextDisabled("not canonical: hover for why");
    }
    for (const std::string& w : c.warnings) {
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextDisabled("Warning");
        ImGui::TableSetColumnIndex(1);
        ImGui::PushStyleColor(ImGuiCol_Text, kWarnColor);
        ImGui::TextWrapped("%s", w.c_str());
        ImGui::PopStyleColor();
    }
    row("Load time", "%.0f ms", c.load_seconds * 1000.0);
    ImGui::EndTable();
}

void slot_section(AppState& app, int index) {
    ClipSlot& slot = app.slots[static_cast<size_t>(index)];
    ImGui::PushID(index);
    const std::string header = slot.label() + " clip";
    if (ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SetNextItemWidth(-64.0f);
        const bool enter = ImGui::InputTextWithHint("##path", "path/to/clip.bvh", app.path_edit[static_cast<size_t>(index)].data(),
                                                    app.path_edit[static_cast<size_t>(index)].size(),
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        ImGui::SameLine();
        if ((ImGui::Button("Open", ImVec2(-1, 0)) || enter) && app.path_edit[static_cast<size_t>(index)][0] != '\0')
            app.request(index, app.path_edit[static_cast<size_t>(index)].data());

        if (slot.loading()) {
            const char spinner[] = "|/-\\";
            ImGui::TextColored(kWarnColor, "%c Loading %s (%.1f s)", spinner[static_cast<int>(ImGui::GetTime() * 8) % 4],
                               slot.requested_path().c_str(), slot.loading_seconds());
        }
        if (!slot.error().empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
            ImGui::TextWrapped("%s", slot.error().c_str());
            ImGui::PopStyleColor();
        }
        if (const LoadedClip* c = slot.clip()) {
            clip_info(*c);
            draw_mapping_section(app, index);
        } else if (!slot.loading()) {
            ImGui::TextDisabled("No clip. Type a path, pick one below, or drop a .bvh on the window.");
        }
        ImGui::Spacing();
    }
    ImGui::PopID();
}

void browser_section(AppState& app) {
    FileBrowser& b = app.browser;
    if (ImGui::Button("Up")) {
        b.up();
        copy_to(app.browser_edit, b.folder);
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::InputText("##folder", app.browser_edit.data(), app.browser_edit.size(), ImGuiInputTextFlags_EnterReturnsTrue)) {
        b.open(app.browser_edit.data());
        copy_to(app.browser_edit, b.folder);
    }
    ImGui::TextDisabled("Load into");
    ImGui::SameLine();
    ImGui::RadioButton("style", &app.browser_target, kStyleSlot);
    ImGui::SameLine();
    ImGui::RadioButton("content", &app.browser_target, kContentSlot);
    ImGui::SameLine();
    ImGui::TextDisabled("(double-click)");
    if (!b.error.empty()) ImGui::TextColored(kErrorColor, "%s", b.error.c_str());

    const float h = std::max(ImGui::GetContentRegionAvail().y - 4.0f, 120.0f);
    if (ImGui::BeginChild("files", ImVec2(0, h), true)) {
        std::string open_dir;
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(b.entries.size()));
        while (clipper.Step()) {
            for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
                const FileBrowser::Entry& e = b.entries[static_cast<size_t>(i)];
                char label[600];
                if (e.is_dir)
                    std::snprintf(label, sizeof(label), "[dir]  %s##%d", e.name.c_str(), i);
                else
                    std::snprintf(label, sizeof(label), "%s##%d", e.name.c_str(), i);
                if (ImGui::Selectable(label, b.selected == i, ImGuiSelectableFlags_AllowDoubleClick)) {
                    b.selected = i;
                    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
                        if (e.is_dir)
                            open_dir = b.path_of(e);
                        else
                            app.request(app.browser_target, b.path_of(e));
                    }
                }
                if (!e.is_dir) {
                    ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 64.0f);
                    ImGui::TextDisabled("%7.1f MB", static_cast<double>(e.size) / 1.0e6);
                }
            }
        }
        if (b.entries.empty() && b.error.empty()) ImGui::TextDisabled("No .bvh files here.");
        if (!open_dir.empty()) {
            b.open(open_dir);
            copy_to(app.browser_edit, b.folder);
        }
    }
    ImGui::EndChild();
}

void synthesis_section(AppState& app) {
    Synthesizer& sy = app.synth;
    ImGui::PushID("synthesis");
    if (ImGui::CollapsingHeader("Model and synthesis", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SetNextItemWidth(-64.0f);
        const bool enter = ImGui::InputTextWithHint("##model", "path/to/model.fsm", app.model_edit.data(), app.model_edit.size(),
                                                    ImGuiInputTextFlags_EnterReturnsTrue);
        ImGui::SameLine();
        if ((ImGui::Button("Load", ImVec2(-1, 0)) || enter) && app.model_edit[0] != '\0') app.request_model(app.model_edit.data());
        if (sy.model_loading())
            ImGui::TextColored(kWarnColor, "Loading model %s ...", sy.requested_model().c_str());
        if (!sy.model_error().empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
            ImGui::TextWrapped("%s", sy.model_error().c_str());
            ImGui::PopStyleColor();
        }
        if (const flow::LoadedModel* m = sy.model())
            draw_model_table(*m, sy.model_path());
        else if (!sy.model_loading())
            ImGui::TextDisabled("No model. Train one with flowstyle-cli train, or put it at assets/models/flowstyle.fsm.");

        ImGui::Spacing();
        if (ImGui::Checkbox("Zero initialise", &app.zero_init)) app.synth_dirty = true;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Start synthesis from the mean pose instead of the content's first frames (the model's context)");
        ImGui::SameLine();
        {
            const flow::LoadedModel* m = sy.model();
            const bool has_prior = m && !m->posture_prior.empty();
            ImGui::BeginDisabled(!has_prior);
            if (ImGui::Checkbox("Posture analogy", &app.posture_analogy)) app.synth_dirty = true;
            ImGui::EndDisabled();
            if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
                ImGui::SetTooltip(has_prior ? "Give the result the style clip's posture against the model's posture prior "
                                              "(keeps the content's gait across walks and runs)"
                                            : "This model has no posture prior (flowstyle-cli prior adds one)");
        }
        ImGui::SameLine();
        ImGui::Checkbox("Auto", &app.auto_synthesize);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Synthesize again whenever a clip, the model or an option changes");
        ImGui::BeginDisabled(!app.can_synthesize());
        if (ImGui::Button("Synthesize", ImVec2(120, 0))) app.synthesize();
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::BeginDisabled(!sy.busy());
        if (ImGui::Button("Cancel", ImVec2(80, 0))) sy.cancel();
        ImGui::EndDisabled();
        if (sy.busy()) {
            char overlay[64];
            std::snprintf(overlay, sizeof(overlay), "%.0f%%  (%.1f s)", 100.0 * static_cast<double>(sy.progress()), sy.elapsed_s());
            ImGui::ProgressBar(sy.progress(), ImVec2(-1, 0), overlay);
        } else if (!app.can_synthesize()) {
            ImGui::TextDisabled("%s", !sy.has_model() ? "Needs a model." : "Needs style and content clips that map to the canonical skeleton.");
        }
        if (!sy.error().empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, kErrorColor);
            ImGui::TextWrapped("%s", sy.error().c_str());
            ImGui::PopStyleColor();
        }
        if (const SynthOutput* o = sy.output()) {
            if (ImGui::BeginTable("result", 2, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) {
                ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed, 92.0f);
                ImGui::TableSetupColumn("v", ImGuiTableColumnFlags_WidthStretch);
                row("Result", "%s", o->description.c_str());
                row("Frames", "%d @ 30 fps%s%s", o->result.motion.num_frames, o->zero_init ? ", zero initialised" : "",
                    o->result.cycled ? ", style cycled" : "");
                if (o->temperature != 1.0f) row("Temperature", "%.2f", static_cast<double>(o->temperature));
                row("Posture", "%s", !o->posture_analogy ? "the flow's own"
                                   : o->group_analogy ? "the style group's, at the content's own root motion"
                                                      : "the style's, against the model's prior");
                row("Style log p", "%.4f nats/dim over %d frames", -o->style_nll_per_dim, o->style_latent_frames);
                row("Time", "%.0f ms", o->seconds * 1000.0);
                ImGui::EndTable();
            }
            ImGui::SetNextItemWidth(-112.0f);
            const bool exp_enter = ImGui::InputTextWithHint("##export", "stylized.bvh", app.export_edit.data(),
                                                            app.export_edit.size(), ImGuiInputTextFlags_EnterReturnsTrue);
            ImGui::SameLine();
            // Through the save dialog, which asks before replacing a file.
            if (ImGui::Button("Export BVH...", ImVec2(-1, 0)) || exp_enter) open_export_dialog(app);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("Ctrl+E");
            ImGui::Checkbox("Canonical 21-joint skeleton", &app.export_canonical);
            if (app.export_canonical) {
                ImGui::Checkbox("Export at the content's frame rate", &app.export_restore_fps);
            } else {
                // Empty: the content's own rig. A BVH of the user's character: retargeted onto it.
                ImGui::SetNextItemWidth(-112.0f);
                ImGui::InputTextWithHint("##exportrig", "onto the content's rig, or your character's BVH", app.export_rig_edit.data(),
                                         app.export_rig_edit.size());
                ImGui::SameLine();
                if (ImGui::Button("Rig...", ImVec2(-1, 0))) open_export_rig_dialog(app);
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("Export onto the skeleton of another BVH file (your character)");
            }
            if (!app.export_status.empty()) {
                ImGui::PushStyleColor(ImGuiCol_Text, app.export_ok ? kOkColor : kErrorColor);
                ImGui::TextWrapped("%s", app.export_status.c_str());
                ImGui::PopStyleColor();
            }
        }
        ImGui::Spacing();
    }
    ImGui::PopID();
}

}  // namespace

float draw_main_menu(AppState& app, bool& reset_cameras) {
    float height = 0.0f;
    // No window border: ImGui strokes it with a quad that reaches a pixel below the bar,
    // into the panels' first row, which would tie the panels to the bar in the panel cache
    // (panel_cache.h) and redraw them every frame with it.
    ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
    const bool open = ImGui::BeginMainMenuBar();
    ImGui::PopStyleVar();
    if (open) {
        if (ImGui::BeginMenu("File")) {
            for (int i = 0; i < kNumSlots; ++i) {
                const LoadedClip* c = app.slots[static_cast<size_t>(i)].clip();
                const std::string label = "Reload " + app.slots[static_cast<size_t>(i)].label();
                if (ImGui::MenuItem(label.c_str(), nullptr, false, c != nullptr)) app.request(i, c->path, c->mapping_file);
            }
            if (ImGui::MenuItem("Export result...", "Ctrl+E", false, app.synth.output() != nullptr)) open_export_dialog(app);
            if (ImGui::BeginMenu("Recent clips", !app.settings.recent_clips.empty())) {
                for (const std::string& p : app.settings.recent_clips) {
                    if (ImGui::BeginMenu(p.c_str())) {
                        if (ImGui::MenuItem("As style")) app.request(kStyleSlot, p);
                        if (ImGui::MenuItem("As content")) app.request(kContentSlot, p);
                        ImGui::EndMenu();
                    }
                }
                ImGui::EndMenu();
            }
            if (ImGui::MenuItem("Add folder...")) app.open_add_folder = true;
            ImGui::Separator();
            if (ImGui::MenuItem("Quit", "Ctrl+Q")) app.quit = true;
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Edit")) {
            if (ImGui::MenuItem("Undo", "Ctrl+Z", false, app.history.can_undo())) app.undo();
            if (ImGui::MenuItem("Redo", "Ctrl+Y", false, app.history.can_redo())) app.redo();
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("View")) {
            ImGui::MenuItem("Floor shadows", nullptr, &app.view.shadows);
            ImGui::MenuItem("World axes", nullptr, &app.view.axes);
            ImGui::MenuItem("Root trajectory", nullptr, &app.view.trajectory);
            ImGui::MenuItem("Link cameras", nullptr, &app.link_cameras);
            if (ImGui::MenuItem("Reset cameras")) reset_cameras = true;
            ImGui::Separator();
            ImGui::MenuItem("Compare: content ghosted on the result", "C", &app.compare.ghost_content);
            ImGui::MenuItem("Foot contacts on the result", "K", &app.compare.contacts);
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("Help")) {
            ImGui::TextUnformatted("Viewports: left drag orbit, right/middle drag pan, wheel zoom,\n"
                                   "double-click or F reframe. Timeline: Space play/pause, Left/Right step,\n"
                                   "Home/End jump. Drop .bvh files on a viewport to load them, a folder\n"
                                   "anywhere to add it to the library. Ctrl+Z / Ctrl+Y undo and redo.");
            ImGui::EndMenu();
        }
        ImGui::SameLine(ImGui::GetWindowWidth() - 260.0f);
        ImGui::TextDisabled("flowstyle 0.1  |  %.0f fps", static_cast<double>(ImGui::GetIO().Framerate));
        height = ImGui::GetWindowSize().y;
        ImGui::EndMainMenuBar();
    }
    return height;
}

void draw_clip_panel(AppState& app, const ImVec2& pos, const ImVec2& size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Clips", nullptr, kPanelFlags);
    if (ImGui::BeginTabBar("clip tabs")) {
        if (ImGui::BeginTabItem("Library")) {
            draw_library_panel(app);
            ImGui::EndTabItem();
        }
        if (ImGui::BeginTabItem("Clips")) {
            synthesis_section(app);
            slot_section(app, kStyleSlot);
            slot_section(app, kContentSlot);
            ImGui::EndTabItem();
        }
        if (ImGui::BeginTabItem("Browse")) {
            browser_section(app);
            ImGui::EndTabItem();
        }
        if (ImGui::BeginTabItem("Model", nullptr, app.model_panel.select_tab ? ImGuiTabItemFlags_SetSelected : 0)) {
            draw_model_tab(app);
            ImGui::EndTabItem();
        }
        app.model_panel.select_tab = false;
        ImGui::EndTabBar();
    }
    ImGui::End();
}

void draw_timeline(AppState& app, const ImVec2& pos, const ImVec2& size) {
    Timeline& t = app.timeline;
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Timeline", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar);
    const bool empty = t.duration_s <= 0.0;
    ImGui::BeginDisabled(empty);
    if (ImGui::Button("|<")) t.seek_frame(0);
    ImGui::SameLine();
    if (ImGui::Button("<")) t.step(-1);
    ImGui::SameLine();
    if (ImGui::Button(t.playing ? "Pause" : "Play", ImVec2(64, 0))) {
        if (!t.playing && !t.loop && t.frame() >= t.num_frames() - 1) t.seek_frame(0);
        t.playing = !t.playing;
    }
    ImGui::SameLine();
    if (ImGui::Button(">")) t.step(1);
    ImGui::SameLine();
    if (ImGui::Button(">|")) t.seek_frame(t.num_frames() - 1);
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &t.loop);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80.0f);
    static const float speeds[] = {0.1f, 0.25f, 0.5f, 1.0f, 2.0f};
    char speed_label[16];
    std::snprintf(speed_label, sizeof(speed_label), "%gx", static_cast<double>(t.speed));
    if (ImGui::BeginCombo("Speed", speed_label)) {
        for (float s : speeds) {
            char l[16];
            std::snprintf(l, sizeof(l), "%gx", static_cast<double>(s));
            if (ImGui::Selectable(l, s == t.speed)) t.speed = s;
        }
        ImGui::EndCombo();
    }
    ImGui::SameLine();
    ImGui::Text("   frame %4d / %d    %6.2f s / %.2f s    %.0f fps", t.frame(), std::max(t.num_frames() - 1, 0), t.time_s,
                t.duration_s, t.fps);

    int f = t.frame();
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::SliderInt("##scrub", &f, 0, std::max(t.num_frames() - 1, 0), "%d", ImGuiSliderFlags_AlwaysClamp))
        t.seek_frame(f);
    // Scrubbing holds playback and resumes it on release, as in a DCC timeline.
    if (ImGui::IsItemActivated() && t.playing) {
        app.resume_after_scrub = true;
        t.playing = false;
    }
    if (ImGui::IsItemDeactivated() && app.resume_after_scrub) {
        app.resume_after_scrub = false;
        t.playing = true;
    }
    ImGui::EndDisabled();
    if (empty) ImGui::TextDisabled("Load a clip to play it.");
    ImGui::End();
}

void draw_error_modal(AppState& app) {
    std::string& current = app.shown_error;
    if (current.empty() && !app.pending_errors.empty()) {
        current = app.pending_errors.front();
        app.pending_errors.pop_front();
        ImGui::OpenPopup("Could not load");
    }
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSizeConstraints(ImVec2(420, 0), ImVec2(720, 400));
    if (ImGui::BeginPopupModal("Could not load", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::PushTextWrapPos(680.0f);
        ImGui::TextColored(kErrorColor, "%s", current.c_str());
        ImGui::PopTextWrapPos();
        ImGui::Spacing();
        ImGui::TextDisabled("What was shown before (if any) is kept; the editor carries on.");
        if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) ||
            ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
            current.clear();
            ImGui::CloseCurrentPopup();
        }
        ImGui::EndPopup();
    }
}

void handle_shortcuts(AppState& app) {
    const ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    Timeline& t = app.timeline;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) t.playing = !t.playing;
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) t.step(-1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) t.step(1);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home))) t.seek_frame(0);
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_End))) t.seek_frame(t.num_frames() - 1);
    if (io.KeyCtrl && ImGui::IsKeyPressed('Q')) app.quit = true;
    if (io.KeyCtrl && ImGui::IsKeyPressed('E', false)) open_export_dialog(app);
    if (!io.KeyCtrl && ImGui::IsKeyPressed('C', false)) app.compare.ghost_content = !app.compare.ghost_content;
    if (!io.KeyCtrl && ImGui::IsKeyPressed('K', false)) app.compare.contacts = !app.compare.contacts;
    if (io.KeyCtrl && !io.KeyShift && ImGui::IsKeyPressed('Z')) app.undo();
    if (io.KeyCtrl && (ImGui::IsKeyPressed('Y') || (io.KeyShift && ImGui::IsKeyPressed('Z')))) app.redo();
}

}  // namespace fs::gui
