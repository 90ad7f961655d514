#include "app/gui/code_cache.h"

#include "core/common/atomic_file.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>

using namespace fs::gui;

namespace {
std::string temp_dir(const char* tag) {
    const auto d = std::filesystem::temp_directory_path() / (std::string("fs_cache_") + tag + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
}
}  // namespace

TEST_CASE("codes survive a reopen and are keyed by model, file hash and mtime", "[gui][cache]") {
    const std::string dir = temp_dir("a");
    const std::string clip = dir + "/clip.bvh";
    REQUIRE(fs::write_file_atomic(clip, "HIERARCHY one").ok());
    auto st = stamp_file(clip);
    REQUIRE(st.ok());
    {
        CodeCache c(dir + "/cache", 42);
        CHECK(c.size() == 0);
        c.put(clip, CachedCode{*st, {1.0f, 2.5f}, {1.25, -0.5}, "bandai", 100});
        REQUIRE(c.save().ok());
    }
    CodeCache again(dir + "/cache", 42);
    CHECK(again.load_error().empty());
    auto hit = again.find(clip, *st);
    REQUIRE(hit.has_value());
    CHECK(hit->code == std::vector<float>{1.0f, 2.5f});
    CHECK(hit->root.forward_mps == 1.25);
    CHECK(hit->root.turning_radps == -0.5);
    CHECK(hit->rig == "bandai");
    CHECK(hit->frames == 100);
    CHECK(CodeCache(dir + "/cache", 43).size() == 0);   // another model
    // The file changes: a new stamp, no hit.
    REQUIRE(fs::write_file_atomic(clip, "HIERARCHY two").ok());
    auto st2 = stamp_file(clip);
    REQUIRE(st2.ok());
    CHECK_FALSE(st2->hash == st->hash);
    CHECK_FALSE(again.find(clip, *st2).has_value());
    FileStamp touched = *st;
    touched.mtime_ns += 1;
    CHECK_FALSE(again.find(clip, touched).has_value());
    std::filesystem::remove_all(dir);
}

TEST_CASE("an entry without the root motion (an older cache) is not used, the others are", "[gui][cache]") {
    const std::string dir = temp_dir("c");
    CodeCache probe(dir, 9);
    REQUIRE(fs::write_file_atomic(probe.path(), R"({"format": 1, "clips": {
        "/a.bvh": {"hash": "00000000000000ff", "mtime_ns": 5, "code": [1.0], "rig": "bandai", "frames": 3},
        "/b.bvh": {"hash": "00000000000000ee", "mtime_ns": 6, "code": [2.0], "root": [1.5, 0.25], "rig": "cmu21", "frames": 4}}})")
                .ok());
    CodeCache old(dir, 9);
    CHECK(old.load_error().empty());
    CHECK(old.size() == 1);
    CHECK_FALSE(old.find("/a.bvh", FileStamp{0xff, 5}).has_value());
    auto b = old.find("/b.bvh", FileStamp{0xee, 6});
    REQUIRE(b.has_value());
    CHECK(b->root.forward_mps == 1.5);
    CHECK(b->root.turning_radps == 0.25);
    std::filesystem::remove_all(dir);
}

TEST_CASE("a malformed cache is empty with a reason, a missing file is an error", "[gui][cache]") {
    const std::string dir = temp_dir("b");
    CodeCache probe(dir, 7);
    REQUIRE(fs::write_file_atomic(probe.path(), "{not json").ok());
    CodeCache bad(dir, 7);
    CHECK(bad.size() == 0);
    CHECK(bad.load_error().find("not a style-code cache") != std::string::npos);
    auto missing = stamp_file(dir + "/none.bvh");
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().str().find("none.bvh") != std::string::npos);
    std::filesystem::remove_all(dir);
}
