// Clip loading off the UI thread.
//
// load_clip() is the whole pipeline for one file, core calls only: read_bvh, map_joints,
// detect_units_axes, to_canonical, and the DisplayMotion the viewports draw (canonical,
// or raw FK scaled to metres when the rig does not map completely). ClipSlot runs it as a
// BackgroundJob (background_job.h); the UI never blocks on parsing.
#pragma once

#include "app/gui/display_motion.h"
#include "core/common/error.h"
#include "core/motion/motion.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/joint_mapping.h"
#include "core/rig/units_axes.h"

#include <memory>
#include <string>
#include <vector>

namespace fs::gui {

struct LoadedClip {
    std::string path;
    std::string name;                   // file name without folder and .bvh
    int source_frames = 0;
    double source_fps = 0.0;
    int source_joints = 0;              // End Sites excluded
    int source_channels = 0;
    std::vector<std::string> warnings;  // from the reader
    JointMapping mapping;
    UnitsAxes units;
    bool canonical = false;             // to_canonical succeeded
    std::string canonical_error;        // why not, when it did not
    DisplayMotion display;
    std::shared_ptr<const CanonicalMotion> motion;   // the canonical motion (synthesis input); null unless canonical
    std::shared_ptr<const Clip> source;              // the file as read: exports write on this rig
    double load_seconds = 0.0;
    std::string mapping_file;           // the JSON joint mapping applied, empty = automatic
};

// `mapping_file`: a JSON joint mapping (core/rig/joint_mapping.h, what the CLI's
// --mapping takes) applied on top of the automatic one; a bad one is the load's error.
Result<LoadedClip> load_clip(const std::string& path, const std::string& mapping_file = {});

}  // namespace fs::gui
