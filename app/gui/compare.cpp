#include "app/gui/compare.h"

#include "core/rig/canonical_skeleton.h"

#include <cmath>

namespace fs::gui {

void contact_markers(const std::vector<style::FootContact>& contacts, int frame, std::span<const glm::vec3> canonical_pose,
                     ViewOverlay& out) {
    out.markers.clear();
    out.marker_colors.clear();
    out.marker_radii.clear();
    for (const style::FootContact& c : contacts) {
        if (frame < c.first || frame > c.last) continue;
        const int toe = c.side == 0 ? kToesL : kToesR;
        const glm::vec3 colour = c.side == 0 ? glm::vec3(1.0f, 0.95f, 0.25f) : glm::vec3(0.85f, 1.0f, 0.25f);
        if (toe < static_cast<int>(canonical_pose.size())) {
            out.markers.push_back(canonical_pose[static_cast<size_t>(toe)]);
            out.marker_colors.push_back(colour);
            out.marker_radii.push_back(0.055f);   // engulfs the toe joint (0.032 m)
        }
        // Where the export holds the toe, when it is not where the toe is now.
        const glm::vec3 held(static_cast<float>(c.planted.x()), static_cast<float>(c.planted.y()), static_cast<float>(c.planted.z()));
        if (out.markers.empty() || glm::length(held - out.markers.back()) > 0.05f) {
            out.markers.push_back(held);
            out.marker_colors.push_back(colour * 0.7f);
            out.marker_radii.push_back(0.035f);
        }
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
        const DisplayMotion& d = result->clip.display;
        const int frame = d.frame_at(time_s);
        if (d.num_frames > 0) contact_markers(result->contacts, frame, d.frame(frame), o);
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
