// Compare: the Content clip ghosted over the Result in the Result viewport (both are on
// the content's root trajectory and canonical body, so they line up frame for frame),
// and the Result's foot contacts marked where the export plants them: the toe's held
// point while a contact covers the shown frame (SynthOutput::contacts, detected by
// core/style/foot_lock.h, the definition the export uses).
#pragma once

#include "app/gui/synthesis.h"
#include "app/gui/viewport.h"

namespace fs::gui {

struct CompareSettings {
    bool ghost_content = false;   // View > Compare: content ghosted on the result
    bool contacts = false;        // View > Foot contacts on the result
};

// Fills `result_view.overlay` for the frame at `time_s` (clears it when there is nothing
// to compare). `content` is the content slot's clip (may be null).
void update_compare(const CompareSettings& settings, const LoadedClip* content, const SynthOutput* result, double time_s,
                    Viewport& result_view);

// The contacts covering `frame`: one marker per side in contact, at the held toe point.
// Colours: the side's limb tint, brightened. Pure, for tests.
void contact_markers(const std::vector<style::FootContact>& contacts, int frame, std::vector<glm::vec3>& positions,
                     std::vector<glm::vec3>& colors);

}  // namespace fs::gui
