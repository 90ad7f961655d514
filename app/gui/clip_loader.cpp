#include "app/gui/clip_loader.h"

#include "core/motion/bvh.h"
#include "core/rig/canonical_motion.h"

#include <chrono>
#include <filesystem>

namespace fs::gui {

Result<LoadedClip> load_clip(const std::string& path, const std::string& mapping_file) {
    const auto t0 = std::chrono::steady_clock::now();
    MappingOverride override_map;
    if (!mapping_file.empty()) {
        auto o = read_mapping_file(mapping_file);
        if (!o) return o.error();
        override_map = std::move(o).value();
    }
    const MappingOverride* overrides = mapping_file.empty() ? nullptr : &override_map;
    auto clip = read_bvh(path);
    if (!clip) return clip.error();
    if (clip->motion.num_frames <= 0) return file_error(path, "the clip has no frames");

    LoadedClip out;
    out.path = path;
    out.name = std::filesystem::path(path).stem().string();
    out.source_frames = clip->motion.num_frames;
    out.source_fps = clip->motion.fps();
    out.source_joints = clip->skeleton.num_joints_without_end_sites();
    out.source_channels = clip->skeleton.num_channels;
    out.warnings = clip->warnings;
    out.mapping_file = mapping_file;

    auto mapping = map_joints(clip->skeleton, overrides);
    if (!mapping) return mapping_file.empty() ? mapping.error() : file_error(mapping_file, mapping.error().str());
    out.mapping = *mapping;

    auto canonical = to_canonical(*clip, overrides);
    if (canonical && canonical->num_frames > 0) {
        out.canonical = true;
        out.units = canonical->units;
        out.mapping = canonical->mapping;
        out.display = display_from_canonical(*canonical);
        out.motion = std::make_shared<const CanonicalMotion>(std::move(canonical).value());
    } else {
        out.canonical_error = canonical ? "no frames after resampling" : canonical.error().str();
        out.units = detect_units_axes(clip->skeleton, clip->motion, out.mapping);
        out.display = display_from_fk(*clip, out.mapping, out.units);
    }
    out.source = std::make_shared<const Clip>(std::move(clip).value());
    out.load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

}  // namespace fs::gui
