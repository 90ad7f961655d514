// flowstyle-cli info FILE.bvh [--json] [--mapping MAP.json] [--model M.fsm]
// What a BVH file holds and how flowstyle reads it: joints, frames, fps, channels, the
// detected rig and joint mapping (canonical -> source), missing and unmapped joints, up
// axis and unit scale; then how it was brought to the model's body (proportions: leg
// scale, floor offset, foot pitch) and its NLL under the model (default: the shipped
// assets/models/flowstyle.fsm), so a user sees at once whether the clip is in the
// model's distribution ("in_distribution": within kInDistributionNats of the model's
// own held-out NLL). A clip the model cannot read (missing joints, too short) still gets
// its report, with the reason, naming the file, in "nll_error".
#include "app/cli/command.h"
#include "app/cli/inputs.h"
#include "app/cli/default_model.h"

#include "core/flow/model_file.h"
#include "core/motion/bvh.h"
#include "core/motion/resample.h"
#include "core/rig/canonical_motion.h"
#include "core/rig/joint_mapping.h"
#include "core/rig/units_axes.h"
#include "core/train/clip_nll.h"
#include "core/train/model_body.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

namespace fs::cli {
namespace {

// A clip scoring within this of the model's own held-out NLL counts as in distribution
// (issue 9's bound for the worst foreign clip).
constexpr double kInDistributionNats = 3.0;

// The canonical reading of the clip and its likelihood under the model.
struct ModelView {
    std::string model_path;
    std::optional<CanonicalMotion> canonical;
    std::optional<train::NllResult> nll;
    double heldout = std::nan("");
    std::string error;   // why there is no NLL (names the file)
};

ModelView view_under_model(const Clip& clip, const MappingOverride* override_map, const std::string& model_path) {
    ModelView v;
    v.model_path = model_path;
    auto loaded = flow::load_model(model_path);
    const BodyProportions body = loaded ? train::body_of(loaded->skeleton) : BodyProportions{};
    if (loaded) v.heldout = loaded->meta.heldout_nll_per_dim;
    auto canonical = to_canonical(clip, override_map, &body);
    if (!canonical) {
        v.error = canonical.error().str();
        return v;
    }
    v.canonical = std::move(canonical.value());
    if (!loaded) {
        v.error = loaded.error().str();
        return v;
    }
    auto r = train::clip_nll_per_dim(loaded->model, loaded->stats, *v.canonical, clip.source);
    if (!r) v.error = r.error().str();
    else v.nll = *r;
    return v;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s.empty() ? "none" : s;
}

struct Options {
    std::string file, mapping_path, model_path = default_model_path();
    bool json = false;
};

int run_info(const Options& o) {
    const std::string& mapping_path = o.mapping_path;
    const std::string& model_path = o.model_path;
    const bool json = o.json;
    auto clip = read_bvh(o.file);
    if (!clip) return fail(clip.error().str());
    print_warnings(clip->warnings);

    MappingOverride override_map;
    if (!mapping_path.empty()) {
        auto o = read_mapping_file(mapping_path);
        if (!o) return fail(o.error().str());
        override_map = std::move(o.value());
    }
    auto mapping = map_joints(clip->skeleton, mapping_path.empty() ? nullptr : &override_map);
    if (!mapping) return fail((mapping_path.empty() ? o.file : mapping_path) + ": " + mapping.error().str());
    const JointMapping& m = *mapping;
    const UnitsAxes u = detect_units_axes(clip->skeleton, clip->motion, m);
    const Skeleton& sk = clip->skeleton;
    const Motion& mo = clip->motion;
    const double fps = nominal_fps(mo.fps());
    const double duration = mo.num_frames * mo.frame_time;
    const ModelView view = view_under_model(*clip, mapping_path.empty() ? nullptr : &override_map, model_path);
    const bool in_distribution = view.nll && std::isfinite(view.heldout) && view.nll->nll_per_dim <= view.heldout + kInDistributionNats;

    if (json) {
        nlohmann::ordered_json j;
        j["file"] = o.file;
        j["joints"] = sk.num_joints_without_end_sites();
        j["end_sites"] = static_cast<int>(sk.joints.size()) - sk.num_joints_without_end_sites();
        j["frames"] = mo.num_frames;
        j["fps"] = fps;
        j["frame_time"] = mo.frame_time;
        j["duration"] = duration;
        j["channels"] = sk.num_channels;
        j["rig"] = m.rig;
        nlohmann::ordered_json map = nlohmann::ordered_json::object();
        for (int c = 0; c < kCanonicalJoints; ++c) {
            const int s = m.source[static_cast<size_t>(c)];
            map[kCanonicalJointNames[static_cast<size_t>(c)]] = s < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(sk.joints[static_cast<size_t>(s)].name);
        }
        j["mapping"] = map;
        j["complete"] = m.complete();
        j["usable"] = m.usable();
        j["missing"] = m.missing;
        j["required_missing"] = m.required_missing;
        j["synthesized"] = m.synthesized;
        j["unmapped"] = m.unmapped;
        j["notes"] = m.notes;
        j["up_axis"] = up_axis_name(u);
        j["metres_per_unit"] = u.metres_per_unit;
        j["unit"] = u.unit;
        j["height_m"] = u.height_m;
        if (view.canonical) {
            const CanonicalMotion& c = *view.canonical;
            nlohmann::ordered_json pr;
            pr["applied"] = c.proportions_applied;
            pr["leg_scale"] = c.leg_scale;
            pr["floor_offset_m"] = c.floor_offset;
            pr["foot_pitch_deg"] = c.foot_pitch * 180.0 / 3.14159265358979323846;
            pr["frames_30fps"] = c.num_frames;
            j["proportions"] = pr;
        } else {
            j["proportions"] = nullptr;
        }
        nlohmann::ordered_json nll;
        nll["model"] = view.model_path;
        nll["nll_per_dim"] = view.nll ? nlohmann::ordered_json(view.nll->nll_per_dim) : nlohmann::ordered_json(nullptr);
        nll["frames"] = view.nll ? view.nll->frames : 0;
        nll["model_heldout_nll_per_dim"] = std::isfinite(view.heldout) ? nlohmann::ordered_json(view.heldout) : nlohmann::ordered_json(nullptr);
        nll["in_distribution"] = in_distribution;
        nll["error"] = view.error.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(view.error);
        j["nll"] = nll;
        nlohmann::ordered_json names = nlohmann::ordered_json::array();
        for (const auto& jt : sk.joints) {
            if (jt.is_end_site) continue;
            nlohmann::ordered_json e;
            e["name"] = jt.name;
            e["parent"] = jt.parent < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(sk.joints[static_cast<size_t>(jt.parent)].name);
            std::string ch;
            for (auto c : jt.channels) {
                if (!ch.empty()) ch += ' ';
                ch += channel_name(c);
            }
            e["channels"] = ch;
            names.push_back(e);
        }
        j["joint_list"] = names;
        j["warnings"] = clip->warnings;
        std::cout << j.dump(2) << "\n";
        return 0;
    }

    std::printf("file:      %s\n", o.file.c_str());
    std::printf("joints:    %d (+%d End Sites), %d channels\n", sk.num_joints_without_end_sites(),
                static_cast<int>(sk.joints.size()) - sk.num_joints_without_end_sites(), sk.num_channels);
    std::printf("frames:    %d at %g fps (frame time %g s), %.3f s\n", mo.num_frames, fps, mo.frame_time, duration);
    std::printf("rig:       %s\n", m.rig.c_str());
    std::printf("up axis:   %s\n", up_axis_name(u).c_str());
    std::printf("units:     %s (%g metres per unit), character ~%.2f m tall\n", u.unit.c_str(), u.metres_per_unit, u.height_m);
    std::printf("mapping:\n");
    for (int c = 0; c < kCanonicalJoints; ++c) {
        const int s = m.source[static_cast<size_t>(c)];
        std::printf("  %-11s <- %s\n", kCanonicalJointNames[static_cast<size_t>(c)], s < 0 ? "(missing)" : sk.joints[static_cast<size_t>(s)].name.c_str());
    }
    std::printf("missing:   %s\n", joined(m.missing).c_str());
    if (!m.usable()) std::printf("           the model cannot do without: %s (name them with --mapping)\n", joined(m.required_missing).c_str());
    std::printf("unmapped:  %s\n", joined(m.unmapped).c_str());
    for (const auto& n : m.notes) std::printf("note:      %s\n", n.c_str());
    if (view.canonical) {
        const CanonicalMotion& c = *view.canonical;
        if (c.proportions_applied)
            std::printf("body:      brought to the model's body: leg scale %.4f, floor %+.3f m, foot pitch %+.1f deg\n", c.leg_scale,
                        c.floor_offset, c.foot_pitch * 180.0 / 3.14159265358979323846);
        else
            std::printf("body:      already the model's body (unchanged)\n");
    }
    if (view.nll)
        std::printf("nll:       %.3f nats/dim under %s (its held-out: %.3f): %s\n", view.nll->nll_per_dim, view.model_path.c_str(),
                    view.heldout, in_distribution ? "in distribution" : "OUT of distribution");
    else
        std::printf("nll:       none: %s\n", view.error.c_str());
    return 0;
}

void declare_info(CLI::App& app, Options& o) {
    app.add_option("FILE.bvh", o.file, "the BVH file to describe")->required();
    add_json(app, o.json);
    app.add_option("--mapping", o.mapping_path, "MAP.json: joint names that override the detected mapping");
    app.add_option("--model", o.model_path, "M.fsm: the model for the proportions and the NLL")->capture_default_str();
}

const Register reg(command<Options>("info",
                                    "joints, frames, fps, channels, detected rig and joint mapping, missing/unmapped joints, up axis, "
                                    "unit scale, proportion scale and NLL under the model (default: the shipped one)",
                                    declare_info, run_info));

}  // namespace
}  // namespace fs::cli
