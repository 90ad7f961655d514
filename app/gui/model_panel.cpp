#include "app/gui/model_panel.h"

#include "app/gui/app_state.h"
#include "app/gui/panels.h"
#include "app/gui/text_field.h"
#include "core/train/model_body.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fs::gui {

namespace {

const ImVec4 kError(1.0f, 0.45f, 0.40f, 1.0f);
const ImVec4 kWarn(0.98f, 0.78f, 0.35f, 1.0f);
const ImVec4 kOk(0.50f, 0.85f, 0.55f, 1.0f);
const char* const kConfigs[] = {"compact", "baseline", "wen2021"};

void wrapped(const ImVec4& color, const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, color);
    ImGui::TextWrapped("%s", text.c_str());
    ImGui::PopStyleColor();
}

std::string folder_of(const std::string& path) {
    const std::filesystem::path p(path);
    return p.has_parent_path() ? p.parent_path().string() : std::string();
}

}  // namespace

void draw_model_table(const flow::LoadedModel& m, const std::string& path) {
    if (!ImGui::BeginTable("model file", 2, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) return;
    ImGui::TableSetupColumn("k", ImGuiTableColumnFlags_WidthFixed, 96.0f);
    ImGui::TableSetupColumn("v", ImGuiTableColumnFlags_WidthStretch);
    const flow::FlowConfig& c = m.model.config();
    row("File", "%s", path.c_str());
    row("Config", "%s: %s conditioner, K = %d steps, tau = %d", c.name.c_str(), c.conditioner.c_str(), c.steps, c.context);
    row("Parameters", "%lld (%.2f M)", static_cast<long long>(m.model.num_trainable()),
        static_cast<double>(m.model.num_trainable()) / 1.0e6);
    row("Trained", "%lld steps, %.2f epochs, %.1f min, seed %llu", static_cast<long long>(m.meta.steps), m.meta.epochs,
        m.meta.train_seconds / 60.0, static_cast<unsigned long long>(m.meta.seed));
    if (std::isfinite(m.meta.heldout_nll_per_dim))
        row("Held-out NLL", "%.4f nats/dim over %lld frames", m.meta.heldout_nll_per_dim, static_cast<long long>(m.meta.heldout_frames));
    else
        row("Held-out NLL", "not measured");
    row("Data", "%s", m.meta.note.empty() ? "(not recorded)" : m.meta.note.c_str());
    const BodyProportions body = train::body_of(m.skeleton);
    row("Body", "%s, legs %.3f m (thigh + shin); clips are brought to it", body.rig.c_str(), body.leg_length());
    ImGui::EndTable();
    if (ImGui::TreeNode("Configuration JSON")) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextUnformatted(c.to_json().dump(2).c_str());
        ImGui::PopTextWrapPos();
        ImGui::TreePop();
    }
}

namespace {

// How the clips were brought to the canonical body (the numbers `info` prints).
void proportions_table(const AppState& app) {
    if (!ImGui::BeginTable("proportions", 4, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg)) return;
    ImGui::TableSetupColumn("Clip");
    ImGui::TableSetupColumn("Leg scale");
    ImGui::TableSetupColumn("Floor");
    ImGui::TableSetupColumn("Foot pitch");
    ImGui::TableHeadersRow();
    for (const ClipSlot& s : app.slots) {
        const LoadedClip* c = s.clip();
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        ImGui::TextUnformatted(s.label().c_str());
        if (!c || !c->motion) {
            ImGui::TableSetColumnIndex(1);
            ImGui::TextDisabled("%s", c ? "not canonical" : "no clip");
            continue;
        }
        const CanonicalMotion& m = *c->motion;
        ImGui::TableSetColumnIndex(1);
        ImGui::Text("%.4f", m.leg_scale);
        ImGui::TableSetColumnIndex(2);
        ImGui::Text("%+.3f m", m.floor_offset);
        ImGui::TableSetColumnIndex(3);
        ImGui::Text("%+.1f deg", m.foot_pitch * 180.0 / 3.14159265358979323846);
    }
    ImGui::EndTable();
}

void load_section(AppState& app) {
    ModelPanel& mp = app.model_panel;
    Synthesizer& sy = app.synth;
    ImGui::SetNextItemWidth(-150.0f);
    const bool enter = ImGui::InputTextWithHint("##model path", "path/to/model.fsm", app.model_edit.data(), app.model_edit.size(),
                                                ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    if ((ImGui::Button("Load", ImVec2(64, 0)) || enter) && app.model_edit[0] != '\0') app.request_model(app.model_edit.data());
    ImGui::SameLine();
    if (ImGui::Button("Browse...", ImVec2(-1, 0)))
        mp.model_dialog.show("Open a model", FileDialog::Mode::Open,
                             sy.model_path().empty() ? std::string() : folder_of(sy.model_path()), {".fsm"});
    if (mp.model_dialog.draw()) app.request_model(mp.model_dialog.chosen());
    if (!app.settings.recent_models.empty()) {
        ImGui::SetNextItemWidth(-1.0f);
        if (ImGui::BeginCombo("##recent models", "Recent models")) {
            for (const std::string& p : app.settings.recent_models)
                if (ImGui::Selectable(p.c_str())) {
                    app.request_model(p);
                    break;
                }
            ImGui::EndCombo();
        }
    }
    if (sy.model_loading()) ImGui::TextColored(kWarn, "Loading model %s ...", sy.requested_model().c_str());
    if (!sy.model_error().empty()) wrapped(kError, sy.model_error());
    if (const flow::LoadedModel* m = sy.model())
        draw_model_table(*m, sy.model_path());
    else if (!sy.model_loading())
        ImGui::TextWrapped("No model loaded. Load one, or train one below.");
    ImGui::Spacing();
    ImGui::TextDisabled("Clips on the model's body");
    proportions_table(app);
}

void train_section(AppState& app) {
    ModelPanel& mp = app.model_panel;
    TrainingJob& job = mp.training;
    const bool busy = job.busy();
    ImGui::BeginDisabled(busy);
    ImGui::SetNextItemWidth(-84.0f);
    ImGui::InputTextWithHint("##train folder", "folder of .bvh clips", mp.train_folder.data(), mp.train_folder.size());
    ImGui::SameLine();
    if (ImGui::Button("Folder...", ImVec2(-1, 0)))
        mp.folder_dialog.show("Training folder", FileDialog::Mode::Folder, mp.train_folder.data(), {".bvh"});
    if (mp.folder_dialog.draw()) copy_to(mp.train_folder, mp.folder_dialog.chosen());
    ImGui::SetNextItemWidth(-84.0f);
    ImGui::InputTextWithHint("##train out", "new_model.fsm", mp.train_out.data(), mp.train_out.size());
    ImGui::SameLine();
    if (ImGui::Button("Save as...", ImVec2(-1, 0)))
        mp.out_dialog.show("Save the new model as", FileDialog::Mode::Save, folder_of(mp.train_out.data()), {".fsm"},
                           mp.train_out[0] ? std::filesystem::path(mp.train_out.data()).filename().string() : "new_model.fsm");
    if (mp.out_dialog.draw()) copy_to(mp.train_out, mp.out_dialog.chosen());
    ImGui::SetNextItemWidth(-84.0f);
    ImGui::Combo("Config", &mp.config, kConfigs, IM_ARRAYSIZE(kConfigs));
    ImGui::SetNextItemWidth(-84.0f);
    ImGui::BeginDisabled(mp.resume);
    ImGui::SliderInt("Context", &mp.context, 1, kMaxContextFrames, "%d frames", ImGuiSliderFlags_AlwaysClamp);
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip(mp.resume ? "A resumed run keeps its model's context"
                                    : "Frames of history each pose is predicted from (30 fps): a longer one holds a\n"
                                      "style longer and trains slower (bench/results/style-context.md)");
    ImGui::SetNextItemWidth(-84.0f);
    ImGui::SliderFloat("Minutes", &mp.minutes, 0.5f, 60.0f, "%.1f min", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Time in training steps; a resumed run counts the time before it");
    ImGui::SetNextItemWidth(-164.0f);
    ImGui::SliderFloat("Eval every", &mp.eval_every, 0.05f, 2.0f, "%.2f epochs", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Epochs between held-out evaluations: the curve's points");
    ImGui::SameLine();
    std::error_code ec;
    const bool has_ckpt = mp.train_out[0] != '\0' && std::filesystem::exists(std::string(mp.train_out.data()) + ".ckpt", ec);
    if (!has_ckpt) mp.resume = false;
    ImGui::BeginDisabled(!has_ckpt);
    ImGui::Checkbox("Resume", &mp.resume);
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip(has_ckpt ? "Continue the checkpoint next to the model file (budgets are totals)"
                                   : "No checkpoint next to this model file yet");
    ImGui::EndDisabled();

    ImGui::BeginDisabled(busy || mp.train_folder[0] == '\0' || mp.train_out[0] == '\0');
    if (ImGui::Button(mp.resume ? "Resume training" : "Train", ImVec2(140, 0))) start_training(app);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!busy);
    if (ImGui::Button("Cancel", ImVec2(80, 0))) job.cancel();
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("Stops after the current step and keeps a checkpoint to resume from");

    const TrainingSnapshot snap = job.snapshot();
    if (busy || !snap.phase.empty()) {
        char overlay[160];
        const train::ProgressInfo& p = snap.progress;
        if (p.step > 0)
            std::snprintf(overlay, sizeof(overlay), "%s: step %lld, epoch %.2f, %.0f%%%s", snap.phase.c_str(), p.step, p.epoch,
                          100.0 * p.fraction, busy && p.eta_s >= 0 ? (", " + train::format_duration(p.eta_s) + " left").c_str() : "");
        else
            std::snprintf(overlay, sizeof(overlay), "%s (%.0f s)", snap.phase.c_str(), job.elapsed_s());
        ImGui::ProgressBar(busy ? job.progress() : static_cast<float>(std::clamp(p.fraction, 0.0, 1.0)), ImVec2(-1, 0), overlay);
        if (!snap.data.empty()) ImGui::TextDisabled("Data: %s", snap.data.c_str());
    }
    if (!snap.curve_nll.empty()) {
        const auto [lo, hi] = std::minmax_element(snap.curve_nll.begin(), snap.curve_nll.end());
        const float pad = std::max((*hi - *lo) * 0.1f, 0.01f);
        char title[96];
        std::snprintf(title, sizeof(title), "held-out NLL %.4f nats/dim (step %.0f)", static_cast<double>(snap.curve_nll.back()),
                      static_cast<double>(snap.curve_step.back()));
        // (ImGui 1.86's PlotLines takes no negative width: give the width itself.)
        ImGui::PlotLines("##heldout", snap.curve_nll.data(), static_cast<int>(snap.curve_nll.size()), 0, title, *lo - pad, *hi + pad,
                         ImVec2(ImGui::GetContentRegionAvail().x, 120));
        ImGui::TextDisabled("%zu evaluations, from %.4f to %.4f", snap.curve_nll.size(), static_cast<double>(snap.curve_nll.front()),
                            static_cast<double>(snap.curve_nll.back()));
    } else if (busy) {
        ImGui::TextDisabled("The held-out NLL curve starts at the first evaluation.");
    }
    if (!mp.train_status.empty()) wrapped(mp.train_ok ? kOk : kError, mp.train_status);
    if (mp.outcome && !busy) {
        ImGui::BeginDisabled(app.synth.model_loading() || app.synth.model_path() == mp.outcome->model_path);
        if (ImGui::Button("Use it", ImVec2(140, 0))) app.request_model(mp.outcome->model_path);
        ImGui::EndDisabled();
        if (app.synth.model_path() == mp.outcome->model_path) {
            ImGui::SameLine();
            ImGui::TextColored(kOk, "in use");
        }
    }
    // The panel is taller than the window: bring the run's progress into view when it
    // starts, when its curve appears and when it ends.
    if ((mp.shown_points == 0) != snap.curve_nll.empty()) mp.scroll_to_end = true;
    mp.shown_points = snap.curve_nll.size();
    if (mp.scroll_to_end) {
        ImGui::SetScrollHereY(1.0f);
        mp.scroll_to_end = false;
    }
}

}  // namespace

void start_training(AppState& app) {
    ModelPanel& mp = app.model_panel;
    TrainingRequest r;
    r.folder = mp.train_folder.data();
    r.out = mp.train_out.data();
    r.config = kConfigs[std::clamp(mp.config, 0, static_cast<int>(IM_ARRAYSIZE(kConfigs)) - 1)];
    r.context = mp.resume ? 0 : mp.context;
    r.minutes = mp.minutes;
    r.eval_every_epochs = mp.eval_every;
    r.resume = mp.resume;
    r.max_steps = mp.max_steps;
    mp.outcome.reset();
    if (Status st = mp.training.start(r); !st) {
        mp.train_ok = false;
        mp.train_status = st.error().str();
        std::fprintf(stderr, "flowstyle: training: %s\n", mp.train_status.c_str());
        return;
    }
    mp.train_ok = true;
    mp.train_status.clear();
    mp.scroll_to_end = true;
}

void start_training(AppState& app, const std::string& folder, const std::string& out, double minutes, long long steps) {
    ModelPanel& mp = app.model_panel;
    copy_to(mp.train_folder, folder);
    copy_to(mp.train_out, out);
    mp.minutes = static_cast<float>(minutes);
    mp.max_steps = steps;
    mp.select_tab = true;
    start_training(app);
}

void poll_training(AppState& app) {
    ModelPanel& mp = app.model_panel;
    std::optional<Result<TrainingOutcome>> r = mp.training.poll();
    if (!r) return;
    if (!*r) {
        mp.train_ok = false;
        mp.train_status = r->error().cancelled() ? "Cancelled before training started." : r->error().str();
        std::fprintf(stderr, "flowstyle: training: %s\n", mp.train_status.c_str());
        return;
    }
    const TrainingOutcome& o = r->value();
    char line[1400];
    if (o.interrupted)
        std::snprintf(line, sizeof(line), "Cancelled at step %lld (%.2f epochs): saved %s; the checkpoint %s resumes it.", o.steps,
                      o.epochs, o.model_path.c_str(), o.checkpoint.c_str());
    else
        std::snprintf(line, sizeof(line), "Trained %lld steps (%.2f epochs, %.1f min): held-out NLL %.4f nats/dim. Saved %s.", o.steps,
                      o.epochs, o.seconds / 60.0, o.heldout_nll_per_dim, o.model_path.c_str());
    mp.train_ok = true;
    mp.train_status = line;
    mp.outcome = o;
    mp.scroll_to_end = true;
    std::fprintf(stderr, "flowstyle: training: %s\n", line);
}

void draw_model_tab(AppState& app) {
    // Its own scrolling region, so bringing the training into view keeps the tabs in place.
    if (!ImGui::BeginChild("model tab", ImVec2(0, 0), false)) {
        ImGui::EndChild();
        return;
    }
    if (ImGui::CollapsingHeader("Model", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushID("load");
        load_section(app);
        ImGui::PopID();
        ImGui::Spacing();
    }
    if (ImGui::CollapsingHeader("Train a new model", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::PushID("train");
        train_section(app);
        ImGui::PopID();
    }
    ImGui::EndChild();
}

}  // namespace fs::gui
