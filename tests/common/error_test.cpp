// Error values: where, what, and the kind a caller tells apart without reading the text.
#include "core/common/error.h"

#include <catch2/catch.hpp>

using namespace fs;

TEST_CASE("errors say where and what, cancellation is a kind, not a message", "[common][errors]") {
    Error e{"walk.bvh", 57, 12, "expected a number"};
    CHECK(e.str() == "walk.bvh:57:12: expected a number");
    CHECK(!e.cancelled());
    CHECK(file_error("a.bvh", "empty").str() == "a.bvh: empty");
    CHECK(make_error("no file").str() == "no file");
    CHECK(make_error("cancelled").kind == ErrorKind::failed);   // the text does not decide
    const Error c = cancelled_error();
    CHECK(c.cancelled());
    CHECK(c.kind == ErrorKind::cancelled);
    const Status s = c;
    REQUIRE(!s);
    CHECK(s.error().cancelled());
}

TEST_CASE("in_file names the file only where the error names none", "[common][errors]") {
    CHECK(in_file(make_error("truncated"), "m.fsm").str() == "m.fsm: truncated");
    const Error deep{"inner.bvh", 3, 4, "bad channel"};
    CHECK(in_file(deep, "outer.bvh").str() == "inner.bvh:3:4: bad channel");   // line and column kept
    CHECK(in_file(cancelled_error(), "a.bvh").cancelled());
}
