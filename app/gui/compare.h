// Compare: the Content clip ghosted over the Result in the Result viewport (both are on
// the content's root trajectory and canonical body, so they line up frame for frame),
// and the Result's foot contacts marked: the toe while a contact covers the shown frame,
// and the point the export holds it at (SynthOutput::contacts, detected by
// core/style/foot_lock.h, the definition the export uses).
#pragma once

#include "app/gui/synthesis.h"
#include "app/gui/viewport.h"

#include <span>
#include <vector>

namespace fs::gui {

struct CompareSettings {
    bool ghost_content = false;   // View > Compare: content ghosted on the result
    bool contacts = false;        // View > Foot contacts on the result
};

// Fills `result_view.overlay` for the frame at `time_s` (clears it when there is nothing
// to compare). `content` is the content slot's clip (may be null).
void update_compare(const CompareSettings& settings, const LoadedClip* content, const SynthOutput* result, double time_s,
                    Viewport& result_view);

// The contacts covering `frame` into out's markers: per side in contact a large marker on
// the toe (`canonical_pose`: the frame's 21 canonical joints) and, when the export holds
// the toe elsewhere (more than 5 cm away: it slides), a small one where it is held.
// Yellow (left) and lime (right): no bone has those colours.
void contact_markers(const std::vector<style::FootContact>& contacts, int frame, std::span<const glm::vec3> canonical_pose,
                     ViewOverlay& out);

}  // namespace fs::gui
