// Training data sources: features directories and BVH input with its features cache.
#include "core/train/data_source.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <unistd.h>

using namespace fs;
namespace stdfs = std::filesystem;

namespace {
struct TempDir {
    stdfs::path path;
    TempDir() {
        path = stdfs::temp_directory_path() / ("fs_data_source_test_" + std::to_string(::getpid()));
        stdfs::create_directories(path);
    }
    ~TempDir() { stdfs::remove_all(path); }
};
}  // namespace

TEST_CASE("BVH input is cached as features and reused while the files are unchanged", "[data_source]") {
    const stdfs::path bandai = stdfs::path(FLOWSTYLE_SHARED_DIR) / "data/bandai/dataset-1";
    if (!stdfs::exists(bandai)) {
        WARN("no " << bandai << ": skipped");
        return;
    }
    TempDir dir;
    // Three real clips, copied so that their modification time can change.
    const char* names[] = {"dataset-1_bow_active_001.bvh", "dataset-1_bow_childish_001.bvh",
                           "dataset-1_bow_feminine_001.bvh"};
    const stdfs::path clips = dir.path / "clips";
    stdfs::create_directories(clips);
    for (const char* n : names) {
        REQUIRE(stdfs::exists(bandai / n));
        stdfs::copy_file(bandai / n, clips / n);
        stdfs::permissions(clips / n, stdfs::perms::owner_write, stdfs::perm_options::add);
    }
    const std::string cache = (dir.path / "model.fsm.features").string();
    DatasetOptions opt;
    opt.test_fraction = 0.34;
    train::DataSourceInfo info;
    auto a = train::load_data({clips.string()}, cache, opt, &info);
    REQUIRE(a.ok());
    CHECK_FALSE(info.cache_hit);
    CHECK(info.files == 3);
    CHECK(a->num_clips() == 3);
    CHECK(train::is_features_dir(cache));

    auto b = train::load_data({clips.string()}, cache, opt, &info);
    REQUIRE(b.ok());
    CHECK(info.cache_hit);
    CHECK(b->poses == a->poses);
    CHECK(b->clip_starts == a->clip_starts);
    CHECK(b->split == a->split);
    CHECK(b->stats.pose_std == a->stats.pose_std);

    // The features directory itself is a data source.
    auto c = train::load_data({cache}, "", opt, &info);
    REQUIRE(c.ok());
    CHECK(info.from_features_dir);
    CHECK(c->poses == a->poses);

    // A touched file invalidates the cache; other options too.
    const auto key = train::source_key({(clips / names[0]).string(), (clips / names[1]).string(),
                                        (clips / names[2]).string()}, opt);
    REQUIRE(key.ok());
    stdfs::last_write_time(clips / names[1], stdfs::last_write_time(clips / names[1]) + std::chrono::seconds(5));
    const auto key2 = train::source_key({(clips / names[0]).string(), (clips / names[1]).string(),
                                         (clips / names[2]).string()}, opt);
    REQUIRE(key2.ok());
    CHECK(*key != *key2);
    auto d = train::load_data({clips.string()}, cache, opt, &info);
    REQUIRE(d.ok());
    CHECK_FALSE(info.cache_hit);
    CHECK(d->poses == a->poses);
    DatasetOptions other = opt;
    other.test_fraction = 0.5;
    auto e = train::load_data({clips.string()}, cache, other, &info);
    REQUIRE(e.ok());
    CHECK_FALSE(info.cache_hit);
}

TEST_CASE("bad data sources are errors", "[data_source]") {
    TempDir dir;
    CHECK_FALSE(train::load_data({}, "", {}).ok());
    CHECK_FALSE(train::load_data({(dir.path / "missing").string()}, "", {}).ok());
    auto r = train::load_data({dir.path.string()}, "", {});   // a folder without BVH files
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("no .bvh files") != std::string::npos);
}
