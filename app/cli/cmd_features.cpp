// flowstyle-cli features PATH... --out DIR [--test-fraction F] [--min-frames N] [--threads N]
//     [--exclude-style NAME]
// Builds the canonical-feature dataset of every BVH under PATH... and writes the .npy export
// train.py reads (core/features/dataset.h), then prints a summary. --exclude-style leaves the
// labeled clips of a style out (train without it, then embed it: the unseen-style test); the
// split of the other clips stays the same.
#include "app/cli/command.h"
#include "app/cli/inputs.h"
#include "core/features/dataset.h"

#include <chrono>
#include <cstdio>

namespace fs::cli {
namespace {

struct Options {
    std::vector<std::string> paths;
    std::string out;
    DatasetOptions dataset;
};

int run_features(const Options& o) {
    const std::vector<std::string>& paths = o.paths;
    const std::string& out = o.out;
    const DatasetOptions& options = o.dataset;
    const auto t0 = std::chrono::steady_clock::now();
    auto data = build_dataset(paths, options);
    if (!data) return fail(data.error().str());
    const auto t1 = std::chrono::steady_clock::now();
    if (auto s = export_npy(*data, out); !s) return fail(s.error().str());
    const auto t2 = std::chrono::steady_clock::now();

    const Dataset& d = *data;
    int test_clips = 0, labeled = 0;
    int64_t test_frames = 0;
    for (int c = 0; c < d.num_clips(); ++c) {
        labeled += d.labels[c].labeled();
        if (d.split[c]) {
            ++test_clips;
            test_frames += d.clip_end(c) - d.clip_starts[c];
        }
    }
    const double build_s = std::chrono::duration<double>(t1 - t0).count();
    const double write_s = std::chrono::duration<double>(t2 - t1).count();
    std::printf("clips: %d (%d labeled)\n", d.num_clips(), labeled);
    std::printf("frames: %lld (%.1f min at 30 fps)\n", static_cast<long long>(d.num_frames()), d.num_frames() / 30.0 / 60.0);
    std::printf("train: %d clips, %lld frames\n", d.num_clips() - test_clips, static_cast<long long>(d.num_frames() - test_frames));
    std::printf("test: %d clips, %lld frames\n", test_clips, static_cast<long long>(test_frames));
    std::printf("windows (32, overlap 8): %lld\n", static_cast<long long>(count_windows(d)));
    std::printf("skipped: %zu\n", d.skipped.size());
    for (const auto& s : d.skipped) std::printf("  %s\n", s.c_str());
    print_warnings(d.warnings);
    if (!options.exclude_styles.empty()) {
        std::string names;
        for (const auto& style : options.exclude_styles) names += (names.empty() ? "'" : ", '") + style + "'";
        std::printf("excluded: %zu clips of style %s\n", d.excluded.size(), names.c_str());
    }
    std::printf("time: %.2f s features (%d threads), %.2f s writing\n", build_s, options.threads, write_s);
    std::printf("wrote %s\n", out.c_str());
    return 0;
}

void declare_features(CLI::App& app, Options& o) {
    app.add_option("PATH", o.paths, "BVH files or folders (searched recursively)")->required();
    add_out(app, o.out, "DIR: the .npy export");
    app.add_option("--test-fraction", o.dataset.test_fraction, "fraction of clips held out (by a hash of the name)")
        ->check(number_in(0, 1))->capture_default_str();
    app.add_option("--min-frames", o.dataset.min_frames, "shorter clips (at 30 fps) are skipped")
        ->check(integer_in(1, 1 << 30))->capture_default_str();
    add_threads(app, o.dataset.threads, 64);
    app.add_option("--exclude-style", o.dataset.exclude_styles, "leave out every clip of this style (the unseen-style test); repeatable");
}

const Register reg(command<Options>("features", "canonical pose + control features of every BVH under PATH..., .npy export for training", declare_features, run_features));

}  // namespace
}  // namespace fs::cli
