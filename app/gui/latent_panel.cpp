#include "app/gui/latent_panel.h"

#include "app/gui/latent_directions.h"
#include "app/gui/panel_layout.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

namespace fs::gui {

namespace {

// After a widget that edits `next`: apply while it changes, commit on release.
void follow(AppState& app, bool changed, const Choices& next) {
    if (changed) app.apply(next);
    if (ImGui::IsItemDeactivatedAfterEdit()) app.commit();
}

}  // namespace

void draw_latent_panel(AppState& app, const ImVec2& pos, const ImVec2& size) {
    ImGui::SetNextWindowPos(pos);
    ImGui::SetNextWindowSize(size);
    ImGui::Begin("Latent", nullptr, kPanelFlags);
    const analysis::Pca& pca = app.library.map().pca;
    Choices next = app.choices;
    const float label_w = 118.0f;
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(6.0f, 3.0f));   // compact: every control fits at 900 px
    ImGui::PushItemWidth(-label_w);

    if (pca.k == 0) {   // short, and wrapped on a narrow panel rather than cut off
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextWrapped("PC sliders appear once the library is embedded.");
        ImGui::PopStyleColor();
    }
    for (int k = 0; k < std::min(pca.k, kLatentSliders); ++k) {
        char label[48];
        std::snprintf(label, sizeof(label), "PC%d  %4.1f%%", k + 1, 100.0 * pca.explained_variance_ratio[static_cast<size_t>(k)]);
        ImGui::PushID(k);
        const bool ch = ImGui::SliderFloat(label, &next.sliders[static_cast<size_t>(k)], -kSliderRange, kSliderRange, "%+.2f sd");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Principal direction %d of the library's style codes (%.1f%% of their variance).\n"
                              "Moves the style's latents along it, in standard deviations. Double-click to type.", k + 1,
                              100.0 * pca.explained_variance_ratio[static_cast<size_t>(k)]);
        follow(app, ch, next);
        ImGui::PopID();
    }
    if (pca.k > 0 && ImGui::SmallButton("Reset sliders")) {
        next.sliders.fill(0.0f);
        app.apply(next);
        app.commit();
    }
    follow(app, ImGui::SliderFloat("Strength", &next.strength, 0.0f, 2.0f, "%.2f"), next);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("0 = the content's own latents (the content unchanged), 1 = the style's, > 1 exaggerates");
    follow(app, ImGui::SliderFloat("Temperature", &next.temperature, 0.0f, 1.5f, "%.2f"), next);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Scales the latents: below 1 calms the motion, 0 gives the mode");
    follow(app, ImGui::SliderFloat("Start from style", &next.style_start, 0.0f, 1.0f, "%.2f"), next);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Where synthesis starts: 1 = the style clip's first poses, 0 = the content's own\n"
                          "(0 with adaptation, 1 without: bench/results/style-adaptation.md)");
    follow(app, ImGui::SliderInt("Adapt steps", &next.adapt_steps, 0, 1000, next.adapt_steps > 0 ? "%d" : "off"), next);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Fine-tunes a copy of the model on each style clip first (a few seconds per new clip,\n"
                          "then cached): the style lands far more often. 0 = off.");
    static const char* modes[] = {"sequence", "statistics", "sampled"};
    if (ImGui::Combo("Latents", &next.latents, modes, 3)) {
        app.apply(next);
        app.commit();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("sequence: the style clip's own latents, frame by frame\nstatistics: the content's latents moved to the "
                          "style's mean and spread\nsampled: drawn from the style's mean and spread with the seed");
    int seed = static_cast<int>(std::min<uint64_t>(next.seed, 2147483647));
    ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - label_w - 110.0f, 60.0f));
    if (ImGui::InputInt("##seed", &seed, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue) && seed >= 0) {
        next.seed = static_cast<uint64_t>(seed);
        app.apply(next);
        app.commit();
    }
    ImGui::SameLine();
    if (ImGui::Button("Another take", ImVec2(104, 0))) {
        // A new draw needs the sampled mode: the other two are deterministic.
        next.seed += 1;
        if (next.latents != 2) next.latents = 2;
        app.apply(next);
        app.commit();
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("A new seed in the sampled mode: the model is probabilistic, every seed is another take");
    ImGui::SameLine();
    ImGui::TextUnformatted("Seed");

    ImGui::Separator();
    const std::string blend_name = next.blend_path.empty() ? std::string("none") : std::filesystem::path(next.blend_path).stem().string();
    if (ImGui::BeginCombo("Blend with", blend_name.c_str())) {
        if (ImGui::Selectable("none", next.blend_path.empty())) {
            next.blend_path.clear();
            app.apply(next);
            app.commit();
        }
        for (const LibraryEntry& e : app.library.entries()) {
            if (e.state != LibraryEntry::State::Embedded) continue;
            if (ImGui::Selectable(e.name.c_str(), e.path == next.blend_path)) {
                next.blend_path = e.path;
                if (next.blend_weight == 0.0f) next.blend_weight = 0.5f;
                app.apply(next);
                app.commit();
            }
        }
        ImGui::EndCombo();
    }
    ImGui::BeginDisabled(next.blend_path.empty());
    follow(app, ImGui::SliderFloat("Blend weight", &next.blend_weight, 0.0f, 1.0f, "%.2f"), next);
    ImGui::EndDisabled();
    ImGui::PopItemWidth();
    ImGui::PopStyleVar();

    // Where the job is: the Result fills in as frames arrive.
    const Synthesizer& sy = app.synth;
    if (sy.busy()) {
        char overlay[64];
        std::snprintf(overlay, sizeof(overlay), "synthesizing %.0f%%", 100.0 * static_cast<double>(sy.progress()));
        ImGui::ProgressBar(sy.progress(), ImVec2(-1, 0), overlay);
    } else if (const SynthOutput* o = sy.output()) {
        ImGui::TextDisabled("%d frames in %.0f ms%s", o->result.motion.num_frames, o->seconds * 1000.0,
                            sy.edit_to_complete_ms() >= 0 ? "" : "");
    }
    ImGui::End();
}

}  // namespace fs::gui
