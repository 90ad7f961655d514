// flowstyle-cli fk FILE.bvh --out P.npy
// World positions of every joint (End Sites excluded), file order, file units, every
// frame at the file's frame rate: float32 (frames, joints, 3).
#include "app/cli/command.h"
#include "app/cli/inputs.h"

#include "core/common/npy.h"
#include "core/motion/bvh.h"
#include "core/motion/forward_kinematics.h"

#include <cstdio>

namespace fs::cli {
namespace {

struct Options {
    std::string in, out;
};

int run_fk(const Options& o) {
    auto clip = read_bvh(o.in);
    if (!clip) return fail(clip.error().str());
    print_warnings(clip->warnings);

    const Skeleton& sk = clip->skeleton;
    std::vector<int> kept;
    for (size_t i = 0; i < sk.joints.size(); ++i)
        if (!sk.joints[i].is_end_site) kept.push_back(static_cast<int>(i));
    const int frames = clip->motion.num_frames;
    std::vector<float> data(static_cast<size_t>(frames) * kept.size() * 3);
    WorldPose pose;
    size_t k = 0;
    for (int f = 0; f < frames; ++f) {
        forward_kinematics(sk, clip->motion.frame(f), pose);
        for (int j : kept)
            for (int a = 0; a < 3; ++a) data[k++] = static_cast<float>(pose.positions[static_cast<size_t>(j)][a]);
    }
    Status s = write_npy(o.out, {frames, static_cast<int64_t>(kept.size()), 3}, data.data());
    if (!s) return fail(s.error().str());
    return 0;
}

void declare_fk(CLI::App& app, Options& o) {
    app.add_option("FILE.bvh", o.in, "the BVH file to read")->required();
    add_out(app, o.out, "P.npy: float32 (frames, joints, 3)");
}

const Register reg(command<Options>("fk", "world positions of every joint (End Sites excluded), float32 (frames, joints, 3), file units", declare_fk, run_fk));

}  // namespace
}  // namespace fs::cli
