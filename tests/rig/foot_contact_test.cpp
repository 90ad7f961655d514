#include "core/rig/foot_contact.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

TEST_CASE("toe floor: the 5th percentile of the heights, whatever their order", "[rig][contact]") {
    std::vector<double> h;
    for (int i = 0; i < 100; ++i) h.push_back(0.01 * ((i * 37) % 100));   // 0, 0.01, ..., 0.99 shuffled
    CHECK(fs::toe_floor(h) == Approx(0.05));
}

TEST_CASE("toe floor: a few frames through the floor do not set it", "[rig][contact]") {
    std::vector<double> h(200, 0.04);
    for (int i = 0; i < 9; ++i) h[static_cast<size_t>(20 * i)] = -0.5;   // 9 of 200 below: under 5 %
    CHECK(fs::toe_floor(h) == Approx(0.04));
    CHECK(fs::toe_floor({0.07}) == Approx(0.07));   // one height is its own floor
}

TEST_CASE("toe floor of no heights is not a number", "[rig][contact]") {
    CHECK(std::isnan(fs::toe_floor({})));
}
