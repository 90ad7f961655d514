#include "app/gui/compare.h"

namespace fs::gui {

void contact_markers(const std::vector<style::FootContact>& contacts, int frame, std::vector<glm::vec3>& positions,
                     std::vector<glm::vec3>& colors) {
    positions.clear();
    colors.clear();
    for (const style::FootContact& c : contacts) {
        if (frame < c.first || frame > c.last) continue;
        positions.emplace_back(static_cast<float>(c.planted.x()), static_cast<float>(c.planted.y()), static_cast<float>(c.planted.z()));
        // Left warm, right cool, as the limbs; lighter so they read against the bones.
        colors.push_back(c.side == 0 ? glm::vec3(1.0f, 0.80f, 0.35f) : glm::vec3(0.55f, 0.85f, 1.0f));
    }
}

void update_compare(const CompareSettings& settings, const LoadedClip* content, const SynthOutput* result, double time_s,
                    Viewport& result_view) {
    ViewOverlay& o = result_view.overlay;
    o.clear();
    if (!result) return;
    if (settings.ghost_content && content && content->display.num_frames > 0) {
        o.ghost = &content->display;
        o.ghost_frame = content->display.frame_at(time_s);
        o.ghost_label = content->name + " (content)";
    }
    if (settings.contacts) {
        const int frame = result->clip.display.frame_at(time_s);
        contact_markers(result->contacts, frame, o.markers, o.marker_colors);
        if (!result->contacts_error.empty()) {
            o.marker_label = "contacts: " + result->contacts_error;
        } else {
            bool left = false, right = false;
            for (const style::FootContact& c : result->contacts)
                if (frame >= c.first && frame <= c.last) (c.side == 0 ? left : right) = true;
            o.marker_label = std::string("contact: ") + (left && right ? "L R" : left ? "L" : right ? "R" : "none") + "  (" +
                             std::to_string(result->contacts.size()) + " in the clip)";
        }
    }
}

}  // namespace fs::gui
