#include "app/gui/script.h"

#include <catch2/catch.hpp>

using fs::gui::parse_script;
using K = fs::gui::ScriptCommand::Kind;

TEST_CASE("every command of the scripted mode parses", "[gui][script]") {
    const std::string text =
        "# a comment\n"
        "load assets/clips/my clip.bvh\n"
        "style a.bvh\n"
        "content  b.bvh  \n"
        "\n"
        "map 0.25 0.75\n"
        "slider 2 -1.5\n"
        "strength 0.8\n"
        "temperature 0.9\n"
        "start 0.5\n"
        "seed 42\n"
        "blend other clip.bvh 0.3\n"
        "undo\nredo\nwait\n"
        "frame 12\n"
        "play 60\n"
        "export out.bvh\n"
        "screenshot shot.png\r\n"
        "quit\n";
    auto r = parse_script(text, "t.txt");
    REQUIRE(r.ok());
    const auto& c = *r;
    REQUIRE(c.size() == 18);
    CHECK(c[0].kind == K::Load);
    CHECK(c[0].path == "assets/clips/my clip.bvh");
    CHECK(c[0].line == 2);
    CHECK(c[2].path == "b.bvh");
    CHECK(c[3].kind == K::Map);
    CHECK(c[3].a == 0.25);
    CHECK(c[3].b == 0.75);
    CHECK(c[4].kind == K::Slider);
    CHECK(c[4].b == 2);
    CHECK(c[4].a == -1.5);
    CHECK(c[7].kind == K::Start);
    CHECK(c[7].a == 0.5);
    CHECK(c[8].a == 42);
    CHECK(c[9].kind == K::Blend);
    CHECK(c[9].path == "other clip.bvh");
    CHECK(c[9].a == Approx(0.3));
    CHECK(c[13].a == 12);
    CHECK(c[14].kind == K::Play);
    CHECK(c[14].a == 60);
    CHECK(c[16].path == "shot.png");
    CHECK(c[17].kind == K::Quit);
    CHECK(c[17].line == 20);
    auto adapt = parse_script("adapt 150\nadapt 0\n", "a.txt");
    REQUIRE(adapt.ok());
    REQUIRE(adapt->size() == 2);
    CHECK((*adapt)[0].kind == K::Adapt);
    CHECK((*adapt)[0].a == 150);
    CHECK((*adapt)[1].a == 0);
}

TEST_CASE("bad scripts name the file and line", "[gui][script]") {
    struct Case { const char* text; const char* message; };
    const Case cases[] = {
        {"wait\njump 3\n", "s.txt:2: unknown command 'jump'"},
        {"style\n", "s.txt:1: style: expected a path"},
        {"map 0.5\n", "s.txt:1: map: expected two numbers, found '0.5'"},
        {"map 1.5 0\n", "s.txt:1: map: X and Y must be in 0..1"},
        {"slider 0 1\n", "s.txt:1: slider: K must be a whole number >= 1"},
        {"strength x\n", "s.txt:1: strength: expected one number, found 'x'"},
        {"strength 3\n", "s.txt:1: strength: A must be in [0, 2]"},
        {"seed -1\n", "s.txt:1: seed: N must be a whole number >= 0"},
        {"blend a.bvh\n", "s.txt:1: blend: expected PATH WEIGHT, found 'a.bvh'"},
        {"blend a.bvh 2\n", "s.txt:1: blend: W must be in [0, 1]"},
        {"frame 1.5\n", "s.txt:1: frame: N must be a whole number >= 0"},
        {"play 0\n", "s.txt:1: play: N must be a whole number in [1, 1000000]"},
        {"play 2.5\n", "s.txt:1: play: N must be a whole number in [1, 1000000]"},
        {"undo now\n", "s.txt:1: undo takes no argument, found 'now'"},
        {"temperature nan\n", "s.txt:1: temperature: expected one number, found 'nan'"},
        {"start 1.5\n", "s.txt:1: start: W must be in [0, 1]"},
        {"start\n", "s.txt:1: start: expected one number, found ''"},
        {"adapt -1\n", "s.txt:1: adapt: N must be a whole number in [0, 1048576]"},
        {"adapt 2.5\n", "s.txt:1: adapt: N must be a whole number in [0, 1048576]"},
        {"adapt 1048577\n", "s.txt:1: adapt: N must be a whole number in [0, 1048576]"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        auto r = parse_script(c.text, "s.txt");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().str() == c.message);
    }
}

TEST_CASE("a missing script file is an error naming it", "[gui][script]") {
    auto r = fs::gui::read_script("/nonexistent/script.txt");
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().str().find("/nonexistent/script.txt") != std::string::npos);
}
