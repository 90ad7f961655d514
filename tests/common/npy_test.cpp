#include "core/common/atomic_file.h"
#include "core/common/npy.h"

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

namespace {
std::string temp_dir() {
    auto d = std::filesystem::temp_directory_path() / ("fs_common_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
}
}  // namespace

TEST_CASE("npy round trip keeps shape, dtype and values", "[npy]") {
    std::string dir = temp_dir();
    std::vector<float> f = {1.5f, -2.25f, 3e-8f, 4e9f, 0.f, 6.f};
    REQUIRE(fs::write_npy(dir + "/f.npy", {2, 3}, f.data()).ok());
    auto a = fs::read_npy(dir + "/f.npy");
    REQUIRE(a.ok());
    CHECK(a->type == fs::NpyType::F32);
    CHECK(a->shape == std::vector<int64_t>{2, 3});
    CHECK(a->to_f32() == f);

    std::vector<int64_t> i = {0, 7, -3};
    REQUIRE(fs::write_npy(dir + "/i.npy", {3}, i.data()).ok());
    auto b = fs::read_npy(dir + "/i.npy");
    REQUIRE(b.ok());
    CHECK(b->shape == std::vector<int64_t>{3});
    CHECK(b->to_i64() == i);
    std::filesystem::remove_all(dir);
}

TEST_CASE("npy reader refuses truncated and foreign files", "[npy]") {
    std::string dir = temp_dir();
    std::vector<double> d(100, 1.0);
    REQUIRE(fs::write_npy(dir + "/d.npy", {10, 10}, d.data()).ok());
    auto bytes = fs::read_file(dir + "/d.npy");
    REQUIRE(bytes.ok());
    REQUIRE(fs::write_file_atomic(dir + "/short.npy", bytes->substr(0, bytes->size() - 8)).ok());
    auto r = fs::read_npy(dir + "/short.npy");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().str().find("truncated") != std::string::npos);
    REQUIRE(fs::write_file_atomic(dir + "/text.npy", "hello").ok());
    CHECK_FALSE(fs::read_npy(dir + "/text.npy").ok());
    CHECK_FALSE(fs::read_npy(dir + "/absent.npy").ok());
    std::filesystem::remove_all(dir);
}

TEST_CASE("atomic write replaces the file and leaves no temporary behind", "[atomic]") {
    std::string dir = temp_dir();
    REQUIRE(fs::write_file_atomic(dir + "/a.txt", "one").ok());
    REQUIRE(fs::write_file_atomic(dir + "/a.txt", "two").ok());
    CHECK(*fs::read_file(dir + "/a.txt") == "two");
    int n = 0;
    for (auto& e : std::filesystem::directory_iterator(dir)) { (void)e; ++n; }
    CHECK(n == 1);
    CHECK_FALSE(fs::write_file_atomic(dir + "/no/such/dir/a.txt", "x").ok());
    std::filesystem::remove_all(dir);
}
