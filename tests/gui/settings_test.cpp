// Settings: the JSON round trip, where the file lives (XDG_CONFIG_HOME, else HOME), a
// missing file (defaults), corrupt files (errors naming the file and line, never a
// throw), the atomic write, and the recent-files list.
#include "app/gui/settings.h"

#include "core/common/atomic_file.h"

#include "gui/temp_dir.h"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

using namespace fs;
using namespace fs::gui;
namespace stdfs = std::filesystem;

namespace {

// Sets an environment variable for one scope.
struct EnvVar {
    std::string name, old;
    bool had;
    EnvVar(const char* n, const char* value) : name(n) {
        const char* o = std::getenv(n);
        had = o != nullptr;
        if (had) old = o;
        if (value) ::setenv(n, value, 1);
        else ::unsetenv(n);
    }
    ~EnvVar() {
        if (had) ::setenv(name.c_str(), old.c_str(), 1);
        else ::unsetenv(name.c_str());
    }
};

Settings sample() {
    Settings s;
    s.recent_clips = {"/data/walk.bvh", "/data/run elderly.bvh"};
    s.recent_models = {"/models/a.fsm"};
    s.library_folders = {"/data", "/more/clips"};
    s.browser_folder = "/data";
    s.window_width = 1280;
    s.window_height = 720;
    s.panel_width = 333.5f;
    s.timeline_height = 120.0f;
    return s;
}

}  // namespace

TEST_CASE("settings round trip through JSON", "[settings]") {
    const Settings s = sample();
    auto back = settings_from_json(settings_to_json(s), "settings.json");
    REQUIRE(back.ok());
    CHECK(back->recent_clips == s.recent_clips);
    CHECK(back->recent_models == s.recent_models);
    CHECK(back->library_folders == s.library_folders);
    CHECK(back->browser_folder == s.browser_folder);
    CHECK(back->window_width == 1280);
    CHECK(back->window_height == 720);
    CHECK(back->panel_width == 333.5f);
    CHECK(back->timeline_height == 120.0f);
}

TEST_CASE("settings: an empty object and unknown keys give the defaults", "[settings]") {
    auto s = settings_from_json(R"({"future_key": [1, 2], "window": {"depth": 3}})", "s.json");
    REQUIRE(s.ok());
    CHECK(s->recent_clips.empty());
    CHECK(s->window_width == 0);
    CHECK(s->panel_width == 0);
}

TEST_CASE("settings: corrupt text is an error with the file and line", "[settings]") {
    auto s = settings_from_json("{\n  \"recent_clips\": [\"a.bvh\",\n  oops\n}", "/cfg/settings.json");
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().file == "/cfg/settings.json");
    CHECK(s.error().line == 3);
    CHECK(s.error().message.find("not valid JSON") != std::string::npos);
    CHECK(s.error().str().rfind("/cfg/settings.json:3:", 0) == 0);

    auto empty = settings_from_json("", "s.json");
    REQUIRE_FALSE(empty.ok());
    CHECK(empty.error().file == "s.json");
}

TEST_CASE("settings: wrong types and ranges are errors that name the key", "[settings]") {
    struct Case { const char* text; const char* key; };
    const Case cases[] = {
        {R"([1, 2])", "object"},
        {R"({"recent_clips": "a.bvh"})", "recent_clips"},
        {R"({"recent_models": [1]})", "recent_models"},
        {R"({"library_folders": {"a": 1}})", "library_folders"},
        {R"({"browser_folder": 3})", "browser_folder"},
        {R"({"window": [800, 600]})", "window"},
        {R"({"window": {"width": -5}})", "width"},
        {R"({"window": {"height": "tall"}})", "height"},
        {R"({"panels": {"panel_width": 1e9}})", "panel_width"},
        {R"({"panels": {"timeline_height": null}})", "timeline_height"},
        {R"({"version": 99})", "version"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        auto s = settings_from_json(c.text, "s.json");
        REQUIRE_FALSE(s.ok());
        CHECK(s.error().file == "s.json");
        CHECK(s.error().message.find(c.key) != std::string::npos);
    }
}

TEST_CASE("settings: long recent lists are cut to kMaxRecent", "[settings]") {
    Settings s;
    for (int i = 0; i < 25; ++i) s.recent_clips.push_back("clip" + std::to_string(i) + ".bvh");
    auto back = settings_from_json(settings_to_json(s), "s.json");
    REQUIRE(back.ok());
    CHECK(back->recent_clips.size() == kMaxRecent);
    CHECK(back->recent_clips.front() == "clip0.bvh");
}

TEST_CASE("settings file: missing gives defaults, write creates the folder atomically, corrupt is an error", "[settings]") {
    test::TempDir dir("settings_test");
    const std::string path = (dir.path / "flowstyle" / "settings.json").string();
    auto missing = read_settings(path);
    REQUIRE(missing.ok());
    CHECK(missing->recent_clips.empty());

    REQUIRE(write_settings(path, sample()).ok());
    auto back = read_settings(path);
    REQUIRE(back.ok());
    CHECK(back->recent_clips == sample().recent_clips);
    for (const auto& e : stdfs::directory_iterator(dir.path / "flowstyle"))   // no temporary left behind
        CHECK(e.path().filename() == "settings.json");

    REQUIRE(write_file_atomic(path, "{\"window\": {\"width\": 800,").ok());
    auto corrupt = read_settings(path);
    REQUIRE_FALSE(corrupt.ok());
    CHECK(corrupt.error().file == path);
    CHECK(corrupt.error().line == 1);

    CHECK_FALSE(write_settings("", sample()).ok());
}

TEST_CASE("settings path: XDG_CONFIG_HOME when absolute, else HOME/.config", "[settings]") {
    {
        EnvVar xdg("XDG_CONFIG_HOME", "/tmp/xdg-test");
        EnvVar home("HOME", "/home/someone");
        CHECK(settings_path() == "/tmp/xdg-test/flowstyle/settings.json");
    }
    {
        EnvVar xdg("XDG_CONFIG_HOME", "relative/dir");   // invalid per the XDG spec: ignored
        EnvVar home("HOME", "/home/someone");
        CHECK(settings_path() == "/home/someone/.config/flowstyle/settings.json");
    }
    {
        EnvVar xdg("XDG_CONFIG_HOME", nullptr);
        EnvVar home("HOME", nullptr);
        CHECK(settings_path().empty());
    }
}

TEST_CASE("add_recent moves an item to the front, once, and caps the list", "[settings]") {
    std::vector<std::string> list;
    add_recent(list, "a");
    add_recent(list, "b");
    add_recent(list, "a");
    CHECK(list == std::vector<std::string>{"a", "b"});
    add_recent(list, "");
    CHECK(list.size() == 2);
    for (int i = 0; i < 20; ++i) add_recent(list, std::to_string(i), 5);
    CHECK(list == std::vector<std::string>{"19", "18", "17", "16", "15"});
}
