// flowstyle-cli features PATH... --out DIR [--test-fraction F] [--min-frames N] [--threads N]
//     [--exclude-style NAME]
// Builds the canonical-feature dataset of every BVH under PATH... and writes the .npy export
// train.py reads (core/features/dataset.h), then prints a summary. --exclude-style leaves the
// labeled clips of a style out (train without it, then embed it: the unseen-style test); the
// split of the other clips stays the same.
#include "app/cli/command.h"
#include "core/features/dataset.h"

#include <chrono>
#include <charconv>
#include <cstdio>

namespace fs::cli {
namespace {

bool parse_double(const std::string& s, double& out) {
    const char* end = s.data() + s.size();
    auto r = std::from_chars(s.data(), end, out);
    return r.ec == std::errc() && r.ptr == end;
}

bool parse_int(const std::string& s, int& out) {
    const char* end = s.data() + s.size();
    auto r = std::from_chars(s.data(), end, out);
    return r.ec == std::errc() && r.ptr == end;
}

int run_features(const std::vector<std::string>& argv) {
    Args args(argv);
    const std::string out = args.value("out");
    const std::string fraction = args.value("test-fraction", "0.1");
    const std::string min_frames = args.value("min-frames", "32");
    const std::string threads = args.value("threads", "2");
    const std::string exclude = args.value("exclude-style");
    if (!args.error.empty()) return fail(args.error, 2);
    const std::vector<std::string> paths = args.positional();
    for (const auto& p : paths)
        if (p.rfind("--", 0) == 0) return fail("unknown option " + p, 2);
    if (paths.empty()) return fail("features: give at least one file or folder", 2);
    if (out.empty()) return fail("features: --out DIR is required", 2);

    DatasetOptions options;
    if (!parse_double(fraction, options.test_fraction) || !(options.test_fraction >= 0 && options.test_fraction <= 1))
        return fail("--test-fraction must be a number in [0, 1], got '" + fraction + "'", 2);
    if (!parse_int(min_frames, options.min_frames) || options.min_frames < 1)
        return fail("--min-frames must be a positive integer, got '" + min_frames + "'", 2);
    if (!parse_int(threads, options.threads) || options.threads < 1 || options.threads > 64)
        return fail("--threads must be an integer in [1, 64], got '" + threads + "'", 2);
    if (!exclude.empty()) options.exclude_styles = {exclude};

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
    if (!exclude.empty()) std::printf("excluded: %zu clips of style '%s'\n", d.excluded.size(), exclude.c_str());
    std::printf("time: %.2f s features (%d threads), %.2f s writing\n", build_s, options.threads, write_s);
    std::printf("wrote %s\n", out.c_str());
    return 0;
}

Register reg({"features", "PATH... --out DIR [--test-fraction F] [--min-frames N] [--threads N] [--exclude-style NAME]",
              "canonical pose + control features of every BVH under PATH..., .npy export for training", run_features});

}  // namespace
}  // namespace fs::cli
