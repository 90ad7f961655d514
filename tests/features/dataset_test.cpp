// Datasets: file discovery, labels, split, standardization, windows, .npy export/import.
#include "core/common/atomic_file.h"
#include "core/common/npy.h"
#include "core/features/dataset.h"
#include "features/synthetic_walker.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <unistd.h>

using namespace fs;
namespace stdfs = std::filesystem;

namespace {

struct TempDir {
    stdfs::path path;
    TempDir() {
        static int counter = 0;
        path = stdfs::temp_directory_path() /
               ("fs_features_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
        stdfs::remove_all(path);
        stdfs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        stdfs::remove_all(path, ec);
    }
    std::string touch(const std::string& rel, const std::string& text = "") const {
        const stdfs::path p = path / rel;
        stdfs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        return p.string();
    }
};

// A different walker per file name; "broken" fails to load, "short" has 10 frames.
Result<CanonicalMotion> synthetic_loader(const std::string& path) {
    if (path.find("broken") != std::string::npos) return file_error(path, "synthetic load failure");
    const double h = split_hash(path);
    const int frames = path.find("short") != std::string::npos ? 10 : 60 + static_cast<int>(h * 90);
    CanonicalMotion m = h < 0.5 ? test::straight_walker(frames, 0.8 + h, 6 * h)
                                : test::turning_walker(frames, 0.6 + h, h < 0.75 ? 0.9 : -0.9, 10 * h);
    for (auto& p : m.positions) p *= 0.9 + 0.2 * h;   // body sizes differ, so only Hips x, z are constant
    return m;
}

// Bandai-like names over a few styles and contents.
std::vector<std::string> make_files(const TempDir& dir, int count) {
    const char* styles[] = {"normal", "elderly", "active", "not-confident"};
    const char* contents[] = {"walk", "walk-turn-left", "run"};
    std::vector<std::string> out;
    for (int i = 0; i < count; ++i) {
        char name[128];
        std::snprintf(name, sizeof name, "%s/dataset-2_%s_%s_%03d.bvh", i % 2 ? "b" : "a/deeper", contents[i % 3], styles[i % 4], i);
        out.push_back(dir.touch(name));
    }
    return out;
}

DatasetOptions synthetic_options() {
    DatasetOptions o;
    o.loader = synthetic_loader;
    return o;
}

}  // namespace

TEST_CASE("parse_label reads Bandai names and leaves everything else unlabeled") {
    ClipLabel l = parse_label("/x/dataset-2/dataset-2_walk-turn-left_elderly_041.bvh");
    CHECK(l.labeled());
    CHECK(l.dataset == "dataset-2");
    CHECK(l.content == "walk-turn-left");
    CHECK(l.style == "elderly");
    CHECK(l.id == "041");
    l = parse_label("dataset-1_walk_not-confident_001.BVH");
    CHECK(l.content == "walk");
    CHECK(l.style == "not-confident");
    for (const char* name : {"walk.bvh", "dataset-1_walk_old.bvh", "mixamo_walk_cycle_01.bvh", "dataset-x_walk_old_001.bvh",
                             "dataset-1_walk_old_001_extra.bvh", "dataset-_walk_old_001.bvh", "dataset-1__old_001.bvh",
                             "dataset-1_walk_old_0.1.bvh", "", "dataset-1_walk_o ld_001.bvh"}) {
        INFO(name);
        const ClipLabel u = parse_label(name);
        CHECK_FALSE(u.labeled());
        CHECK(u.dataset.empty());
        CHECK(u.content.empty());
    }
}

TEST_CASE("parse_label checks styles against a dataset-N.styles.txt beside the data") {
    TempDir dir;
    dir.touch("dataset-7.styles.txt", "dataset-7_sleepy\r\ndataset-7_brisk\n");
    const std::string listed = dir.touch("dataset-7/sub/dataset-7_walk_brisk_001.bvh");
    const std::string unlisted = dir.touch("dataset-7/dataset-7_walk_angry_001.bvh");
    CHECK(parse_label(listed).style == "brisk");
    CHECK_FALSE(parse_label(unlisted).labeled());
}

TEST_CASE("parse_label on the real Bandai files: every clip labeled with a listed content") {
    const stdfs::path dir = stdfs::path(FLOWSTYLE_SHARED_DIR) / "data" / "bandai";
    if (!stdfs::exists(dir)) {
        WARN("no " << dir.string() << ": skipping");
        return;
    }
    auto files = find_bvh_files({dir.string()});
    REQUIRE(files.ok());
    CHECK(files->size() > 100);
    std::set<std::string> contents;
    for (const char* ds : {"dataset-1", "dataset-2"}) {
        std::ifstream in(dir / (std::string(ds) + ".contents.txt"));
        for (std::string line; std::getline(in, line);) {
            while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
            if (!line.empty()) contents.insert(line);
        }
    }
    REQUIRE(!contents.empty());
    for (const auto& f : *files) {
        const ClipLabel l = parse_label(f);
        INFO(f);
        REQUIRE(l.labeled());
        CHECK(contents.count(l.dataset + "_" + l.content) == 1);
    }
}

TEST_CASE("find_bvh_files: recursive, sorted, both cases, files taken as given, missing paths refused") {
    TempDir dir;
    const std::string a = dir.touch("z/b.bvh"), b = dir.touch("a.BVH"), c = dir.touch("z/deep/er/c.bvh");
    dir.touch("notes.txt");
    dir.touch("z/bvh");
    const std::string other = dir.touch("x.motion");
    auto files = find_bvh_files({dir.path.string(), other, a});
    REQUIRE(files.ok());
    std::vector<std::string> want = {b, other, a, c};
    std::sort(want.begin(), want.end());
    CHECK(*files == want);
    auto missing = find_bvh_files({(dir.path / "nope").string()});
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().str().find("nope") != std::string::npos);
}

TEST_CASE("split: by file name only, reproducible, about the requested fraction") {
    int tests = 0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
        const std::string name = "dataset-2_walk_normal_" + std::to_string(i) + ".bvh";
        const bool t = is_test_clip("/a/" + name, 0.1);
        CHECK(t == is_test_clip("/elsewhere/b/" + name, 0.1));   // folder does not matter
        CHECK(t == is_test_clip(name, 0.1));
        tests += t;
        const double h = split_hash(name);
        CHECK(h >= 0.0);
        CHECK(h < 1.0);
    }
    CHECK(tests > n * 0.08);
    CHECK(tests < n * 0.12);
    CHECK_FALSE(is_test_clip("x.bvh", 0.0));
    CHECK(is_test_clip("x.bvh", 1.0));
}

TEST_CASE("build_dataset: deterministic for any thread count, skips with reasons, standardizes by the training split") {
    TempDir dir;
    const std::vector<std::string> files = make_files(dir, 60);
    const std::string broken = dir.touch("b/dataset-2_walk_normal_broken.bvh");
    const std::string too_short = dir.touch("a/short.bvh");

    DatasetOptions one = synthetic_options();
    one.threads = 1;
    DatasetOptions two = synthetic_options();
    two.threads = 2;
    auto d1 = build_dataset({dir.path.string()}, one);
    auto d2 = build_dataset({dir.path.string()}, two);
    REQUIRE(d1.ok());
    REQUIRE(d2.ok());
    CHECK(d1->paths == d2->paths);
    CHECK(d1->split == d2->split);
    CHECK(d1->clip_starts == d2->clip_starts);
    CHECK(d1->poses == d2->poses);
    CHECK(d1->controls == d2->controls);

    const Dataset& d = *d2;
    REQUIRE(d.num_clips() == 60);
    REQUIRE(d.skipped.size() == 2);
    // In sorted path order: a/short.bvh, then b/..._broken.bvh.
    CHECK(d.skipped[0].find("short.bvh: 10 frames, fewer than the minimum 32") != std::string::npos);
    CHECK(d.skipped[1].find("synthetic load failure") != std::string::npos);
    CHECK(d.skipped[1].find("broken") != std::string::npos);
    CHECK(std::is_sorted(d.paths.begin(), d.paths.end()));
    for (int c = 0; c < d.num_clips(); ++c) {
        CHECK(d.labels[c].labeled());
        CHECK(d.split[c] == (is_test_clip(d.paths[c], 0.1) ? 1 : 0));
        CHECK(d.clip_end(c) - d.clip_starts[c] >= 60);
    }
    const int tests = static_cast<int>(std::count(d.split.begin(), d.split.end(), 1));
    CHECK(tests >= 1);
    CHECK(tests < 20);

    // Training rows: mean ~0, std ~1 per channel, every channel (no constant channels:
    // the smoothed root leaves the hip sway in Hips x and z).
    std::vector<double> s(kPoseDim + kControlDim), s2(kPoseDim + kControlDim);
    int64_t rows = 0;
    for (int c = 0; c < d.num_clips(); ++c) {
        if (d.split[c]) continue;
        for (int64_t r = d.clip_starts[c]; r < d.clip_end(c); ++r, ++rows)
            for (int k = 0; k < kPoseDim + kControlDim; ++k) {
                const double v = k < kPoseDim ? d.poses[r * kPoseDim + k] : d.controls[r * kControlDim + k - kPoseDim];
                s[k] += v;
                s2[k] += v * v;
            }
    }
    for (int k = 0; k < kPoseDim + kControlDim; ++k) {
        INFO("channel " << k);
        const double mean = s[k] / rows, var = std::max(0.0, s2[k] / rows - mean * mean);
        INFO("mean " << mean << " var " << var);
        CHECK(std::abs(mean) < 1e-4);
        if (k < kPoseDim) CHECK(d.stats.pose_std[k] > kStdFloor);
        CHECK(std::sqrt(var) == Approx(1.0).margin(1e-3));
    }
    // Destandardizing gives the raw features of a clip back.
    const int c = 3;
    const PoseFeatures raw = compute_features(*synthetic_loader(d.paths[c]));
    std::vector<float> p(d.poses.begin() + d.clip_starts[c] * kPoseDim, d.poses.begin() + d.clip_end(c) * kPoseDim);
    std::vector<float> q(d.controls.begin() + d.clip_starts[c] * kControlDim, d.controls.begin() + d.clip_end(c) * kControlDim);
    d.stats.destandardize(p.data(), q.data(), d.clip_end(c) - d.clip_starts[c]);
    for (size_t i = 0; i < p.size(); ++i) CHECK(p[i] == Approx(raw.poses[i]).margin(1e-5));
    for (size_t i = 0; i < q.size(); ++i) CHECK(q[i] == Approx(raw.controls[i]).margin(1e-4));
}

TEST_CASE("build_dataset: one-sided splits are fixed, nothing usable is an error") {
    TempDir dir;
    make_files(dir, 3);
    DatasetOptions o = synthetic_options();
    o.test_fraction = 0.0;
    auto none = build_dataset({dir.path.string()}, o);
    REQUIRE(none.ok());
    CHECK(std::count(none->split.begin(), none->split.end(), 1) == 0);
    o.test_fraction = 1e-9;   // nothing hashes that low: one clip is moved to test
    auto some = build_dataset({dir.path.string()}, o);
    REQUIRE(some.ok());
    CHECK(std::count(some->split.begin(), some->split.end(), 1) == 1);
    o.test_fraction = 1.0;   // everything hashes below: one clip is moved to train
    auto most = build_dataset({dir.path.string()}, o);
    REQUIRE(most.ok());
    CHECK(std::count(most->split.begin(), most->split.end(), 0) == 1);

    TempDir bad;
    bad.touch("x/broken.bvh");
    auto fail = build_dataset({bad.path.string()}, synthetic_options());
    REQUIRE_FALSE(fail.ok());
    CHECK(fail.error().str().find("broken.bvh") != std::string::npos);
    TempDir empty;
    CHECK_FALSE(build_dataset({empty.path.string()}, synthetic_options()).ok());
}

TEST_CASE("build_dataset: exclude_styles leaves a style out, keeps the others' split, refuses unknown styles") {
    TempDir dir;
    make_files(dir, 40);
    dir.touch("b/unlabeled_elderly.bvh");   // not a Bandai name: never excluded by style
    DatasetOptions o = synthetic_options();
    auto all = build_dataset({dir.path.string()}, o);
    REQUIRE(all.ok());
    o.exclude_styles = {"elderly"};
    auto some = build_dataset({dir.path.string()}, o);
    REQUIRE(some.ok());
    CHECK(some->excluded.size() == 10);   // styles cycle over 4: files 1, 5, 9, ...
    CHECK(some->num_clips() == all->num_clips() - 10);
    for (const auto& p : some->excluded) CHECK(parse_label(p).style == "elderly");
    for (int c = 0; c < some->num_clips(); ++c) {
        CHECK(some->labels[c].style != "elderly");
        CHECK(some->split[c] == (is_test_clip(some->paths[c], 0.1) ? 1 : 0));
    }
    CHECK(std::find(some->paths.begin(), some->paths.end(), (dir.path / "b/unlabeled_elderly.bvh").string()) !=
          some->paths.end());
    CHECK(all->excluded.empty());

    o.exclude_styles = {"Elderly"};   // styles are matched exactly
    auto typo = build_dataset({dir.path.string()}, o);
    REQUIRE_FALSE(typo.ok());
    CHECK(typo.error().message.find("'Elderly'") != std::string::npos);
    TempDir one;
    one.touch("dataset-2_walk_elderly_001.bvh");
    o.exclude_styles = {"elderly"};
    CHECK_FALSE(build_dataset({one.path.string()}, o).ok());
}

TEST_CASE("count_windows: 32 frames, overlap 8, inside clips") {
    Dataset d;
    d.clip_starts = {0, 100, 120, 176};
    d.controls.resize(static_cast<size_t>(250) * kControlDim);
    // clip 0: 100 frames -> starts 0, 24, 48 (72 + 32 > 100); clip 1: 20 frames -> none;
    // clip 2: 56 frames -> 120, 144; clip 3: 74 frames -> 176, 200.
    CHECK(count_windows(d) == 7);
    CHECK(count_windows(d, 10, 0) == 10 + 2 + 5 + 7);
    CHECK(count_windows(d, 56, 0) == 1 + 1 + 1);   // a clip of exactly `length` frames counts
    CHECK(count_windows(d, 32, 32) == 0);
    CHECK(count_windows(d, 0, 0) == 0);
    CHECK(count_windows(d, 8, -1) == 0);
}

TEST_CASE("export_npy writes train.py's format and import_npy reads it back") {
    TempDir dir;
    make_files(dir, 25);
    auto built = build_dataset({dir.path.string()}, synthetic_options());
    REQUIRE(built.ok());
    const Dataset& d = *built;
    const std::string out = (dir.path / "out" / "nested").string();
    REQUIRE(export_npy(d, out).ok());

    auto poses = read_npy(out + "/poses.npy");
    REQUIRE(poses.ok());
    CHECK(poses->type == NpyType::F32);
    CHECK(poses->shape == std::vector<int64_t>{d.num_frames(), 63});
    auto controls = read_npy(out + "/controls.npy");
    REQUIRE(controls.ok());
    CHECK(controls->type == NpyType::F32);
    CHECK(controls->shape == std::vector<int64_t>{d.num_frames(), 3});
    auto starts = read_npy(out + "/clip_starts.npy");
    REQUIRE(starts.ok());
    CHECK(starts->type == NpyType::I64);
    CHECK(starts->to_i64() == d.clip_starts);
    auto split = read_npy(out + "/split.npy");
    REQUIRE(split.ok());
    CHECK(split->type == NpyType::U8);
    CHECK(split->bytes == d.split);
    for (const char* name : {"pose_mean.npy", "pose_std.npy", "control_mean.npy", "control_std.npy"}) {
        auto a = read_npy(out + "/" + name);
        REQUIRE(a.ok());
        CHECK(a->type == NpyType::F32);
        CHECK(a->shape == std::vector<int64_t>{std::string(name).rfind("pose", 0) == 0 ? 63 : 3});
    }
    auto labels_text = read_file(out + "/labels.json");
    REQUIRE(labels_text.ok());
    const nlohmann::json labels = nlohmann::json::parse(*labels_text);
    REQUIRE(labels["clips"].size() == 25);
    CHECK(labels["clips"][4]["path"] == d.paths[4]);
    CHECK(labels["clips"][4]["style"] == d.labels[4].style);
    CHECK(labels["clips"][4]["frames"] == d.clip_end(4) - d.clip_starts[4]);

    auto back = import_npy(out);
    REQUIRE(back.ok());
    CHECK(back->poses == d.poses);
    CHECK(back->controls == d.controls);
    CHECK(back->clip_starts == d.clip_starts);
    CHECK(back->split == d.split);
    CHECK(back->paths == d.paths);
    CHECK(back->stats.pose_mean == d.stats.pose_mean);
    CHECK(back->stats.pose_std == d.stats.pose_std);
    CHECK(back->stats.control_mean == d.stats.control_mean);
    CHECK(back->stats.control_std == d.stats.control_std);
    for (int c = 0; c < d.num_clips(); ++c) {
        CHECK(back->labels[c].content == d.labels[c].content);
        CHECK(back->labels[c].style == d.labels[c].style);
        CHECK(back->labels[c].id == d.labels[c].id);
    }

    // train.py's minimum (no split, stats or labels): its every-10th-clip rule.
    TempDir minimal;
    for (const char* name : {"poses.npy", "controls.npy", "clip_starts.npy"})
        stdfs::copy_file(out + "/" + name, minimal.path / name);
    auto min = import_npy(minimal.path.string());
    REQUIRE(min.ok());
    for (int c = 0; c < min->num_clips(); ++c) CHECK(min->split[c] == (c % 10 == 9 ? 1 : 0));
    CHECK(min->stats.pose_std == std::vector<float>(63, 1.0f));

    // Broken exports are refused with the file named.
    const std::vector<int64_t> bad_starts = {0, 5, 5};
    REQUIRE(write_npy((minimal.path / "clip_starts.npy").string(), {3}, bad_starts.data()).ok());
    auto bad = import_npy(minimal.path.string());
    REQUIRE_FALSE(bad.ok());
    CHECK(bad.error().str().find("clip_starts.npy") != std::string::npos);
    const std::vector<float> wrong(10 * 62);
    REQUIRE(write_npy((minimal.path / "poses.npy").string(), {10, 62}, wrong.data()).ok());
    auto bad_shape = import_npy(minimal.path.string());
    REQUIRE_FALSE(bad_shape.ok());
    CHECK(bad_shape.error().str().find("poses.npy: unexpected shape (10,62)") != std::string::npos);
    CHECK_FALSE(import_npy((dir.path / "nowhere").string()).ok());
    CHECK_FALSE(export_npy(Dataset{}, out).ok());
}

TEST_CASE("build_dataset and export on real Bandai clips") {
    const stdfs::path dir = stdfs::path(FLOWSTYLE_SHARED_DIR) / "data" / "bandai";
    if (!stdfs::exists(dir)) {
        WARN("no " << dir.string() << ": skipping");
        return;
    }
    std::vector<std::string> files;
    for (const char* name : {"dataset-1/dataset-1_walk_normal_001.bvh", "dataset-1/dataset-1_run_old_001.bvh",
                             "dataset-2/dataset-2_walk-turn-left_elderly_001.bvh", "dataset-2/dataset-2_walk-turn-right_active_001.bvh",
                             "dataset-2/dataset-2_run_feminine_021.bvh", "dataset-2/dataset-2_walk_youthful_001.bvh"})
        if (stdfs::exists(dir / name)) files.push_back((dir / name).string());
    REQUIRE(files.size() >= 3);
    auto d = build_dataset(files);
    REQUIRE(d.ok());
    CHECK(d->skipped.empty());
    CHECK(d->num_clips() == static_cast<int>(files.size()));
    CHECK(std::count(d->split.begin(), d->split.end(), 1) >= 1);
    for (int c = 0; c < d->num_clips(); ++c) CHECK(d->labels[c].labeled());
    for (float v : d->poses) REQUIRE(std::isfinite(v));
    // Walking forward: the mean raw forward velocity of the training clips is positive and
    // person-sized; the heads are 1.4-2 m above the floor.
    CHECK(d->stats.control_mean[0] > 0.3f);
    CHECK(d->stats.control_mean[0] < 4.0f);
    CHECK(d->stats.pose_mean[3 * kHead + 1] > 1.3f);
    CHECK(d->stats.pose_mean[3 * kHead + 1] < 2.0f);
    TempDir out;
    REQUIRE(export_npy(*d, out.path.string()).ok());
    auto back = import_npy(out.path.string());
    REQUIRE(back.ok());
    CHECK(back->poses == d->poses);
}

TEST_CASE("build_dataset keeps the reader's warnings: a file cut off mid-frame loads up to its last full frame and says so") {
    const stdfs::path real = stdfs::path(FLOWSTYLE_SHARED_DIR) / "data" / "bandai" / "dataset-2" / "dataset-2_walk_normal_001.bvh";
    if (!stdfs::exists(real)) {
        WARN("no " << real.string() << ": skipping");
        return;
    }
    std::ifstream in(real, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    TempDir dir;
    const std::string whole = dir.touch("whole.bvh", text);
    const std::string cut = dir.touch("cut.bvh", text.substr(0, text.size() * 3 / 5));
    auto d = build_dataset({whole, cut});
    REQUIRE(d.ok());
    REQUIRE(d->num_clips() == 2);
    REQUIRE(d->warnings.size() == 1);
    CHECK(d->warnings[0].find("cut.bvh: Frames: says") != std::string::npos);
    CHECK(d->warnings[0].find("but the data ends after") != std::string::npos);
    const int c = d->paths[0] == cut ? 0 : 1;
    CHECK(d->clip_end(c) - d->clip_starts[c] < d->clip_end(1 - c) - d->clip_starts[1 - c]);
}
