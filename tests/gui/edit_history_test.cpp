#include "app/gui/edit_history.h"

#include <catch2/catch.hpp>

using fs::gui::Choices;
using fs::gui::EditHistory;

namespace {
Choices with_strength(float a) {
    Choices c;
    c.strength = a;
    return c;
}
}  // namespace

TEST_CASE("undo and redo walk the committed states", "[gui][history]") {
    EditHistory h(with_strength(1.0f));
    CHECK_FALSE(h.can_undo());
    CHECK_FALSE(h.can_redo());
    CHECK(h.commit(with_strength(0.5f)));
    CHECK_FALSE(h.commit(with_strength(0.5f)));   // no change, no entry
    CHECK(h.commit(with_strength(0.2f)));
    CHECK(h.size() == 3);
    CHECK(h.undo().strength == 0.5f);
    CHECK(h.undo().strength == 1.0f);
    CHECK_FALSE(h.can_undo());
    CHECK(h.undo().strength == 1.0f);             // at the start: unchanged
    CHECK(h.redo().strength == 0.5f);
    CHECK(h.redo().strength == 0.2f);
    CHECK_FALSE(h.can_redo());
    CHECK(h.redo().strength == 0.2f);
}

TEST_CASE("a new choice after undo drops the redo branch", "[gui][history]") {
    EditHistory h;
    h.commit(with_strength(0.5f));
    h.commit(with_strength(0.2f));
    h.undo();
    Choices c = with_strength(0.5f);
    c.style_path = std::string("old.bvh");
    CHECK(h.commit(c));
    CHECK_FALSE(h.can_redo());
    CHECK(h.current().style_path == "old.bvh");
    CHECK(h.undo().strength == 0.5f);
    CHECK(h.current().style_path.empty());
}

TEST_CASE("the history is bounded and reset starts over", "[gui][history]") {
    EditHistory h(Choices{}, 4);
    for (int i = 1; i <= 10; ++i) h.commit(with_strength(static_cast<float>(i)));
    CHECK(h.size() == 4);
    CHECK(h.current().strength == 10.0f);
    h.undo();
    h.undo();
    CHECK(h.undo().strength == 7.0f);
    CHECK_FALSE(h.can_undo());
    h.reset(with_strength(3.0f));
    CHECK(h.size() == 1);
    CHECK_FALSE(h.can_undo());
    CHECK(h.current().strength == 3.0f);
}

TEST_CASE("every field of Choices takes part in the comparison", "[gui][history]") {
    const Choices base;
    std::vector<Choices> variants(13, base);
    variants[0].style_path = std::string(1, 's');
    variants[1].content_path = std::string(1, 'c');
    variants[2].map_active = true;
    variants[3].map_x = 0.1f;
    variants[4].map_y = 0.1f;
    variants[5].sliders[3] = 1.0f;
    variants[6].strength = 0.3f;
    variants[7].temperature = 0.5f;
    variants[8].latents = 2;
    variants[9].seed = 5;
    variants[10].blend_path = std::string(1, 'b');
    variants[11].blend_weight = 0.4f;
    variants[12].style_start = 0.5f;
    for (const Choices& v : variants) {
        EditHistory h(base);
        CHECK(h.commit(v));
    }
}
