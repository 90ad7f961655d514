#include "app/gui/style_map.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fs::gui;

TEST_CASE("the map is normalised into the unit square with one scale and a margin", "[gui][map]") {
    const std::vector<float> y = {-10, 0, 10, 0, 0, 5};   // width 20, height 5
    auto xy = normalise_map(y, 0.1f);
    REQUIRE(xy.size() == 6);
    CHECK(xy[0] == Approx(0.1f));
    CHECK(xy[2] == Approx(0.9f));
    CHECK(xy[4] == Approx(0.5f));
    // y keeps the x scale (0.8 / 20 per unit): centred, 5 units tall = 0.2.
    CHECK(xy[5] - xy[1] == Approx(0.2f));
    CHECK((xy[1] + xy[5]) / 2 == Approx(0.5f));
    CHECK(normalise_map({3, 3, 3, 3}) == std::vector<float>{0.5f, 0.5f, 0.5f, 0.5f});
    CHECK(normalise_map({}).empty());
}

TEST_CASE("kernel weights: on a point it dominates, half way they share, far away the nearest wins", "[gui][map]") {
    const std::vector<float> xy = {0.2f, 0.5f, 0.8f, 0.5f, 0.5f, 0.9f};
    auto on = kernel_weights(xy, 0.2f, 0.5f, 0.05f);
    REQUIRE(on.index.size() == 1);   // the others are below 1% of it
    CHECK(on.index[0] == 0);
    CHECK(on.weight[0] == 1.0f);
    auto mid = kernel_weights(xy, 0.5f, 0.5f, 0.2f, 2);
    REQUIRE(mid.index.size() == 2);
    CHECK(mid.weight[0] == Approx(0.5f));
    CHECK(mid.weight[1] == Approx(0.5f));
    auto far = kernel_weights(xy, 100.0f, 100.0f, 0.01f);
    REQUIRE(far.index.size() == 1);
    CHECK(far.index[0] == 2);
    CHECK(kernel_weights({}, 0.5f, 0.5f, 0.1f).index.empty());
}

TEST_CASE("weights move continuously with the cursor and sum to 1", "[gui][map]") {
    const std::vector<float> xy = {0.2f, 0.5f, 0.8f, 0.5f};
    float prev = 1.0f;
    for (int i = 0; i <= 20; ++i) {
        const float x = 0.2f + 0.6f * static_cast<float>(i) / 20.0f;
        auto w = kernel_weights(xy, x, 0.5f, 0.15f, 2);
        float w0 = 0, sum = 0;
        for (size_t j = 0; j < w.index.size(); ++j) {
            sum += w.weight[j];
            if (w.index[j] == 0) w0 = w.weight[j];
        }
        CHECK(sum == Approx(1.0f));
        CHECK(w0 <= prev + 1e-6f);   // the first point's share falls as the cursor leaves it
        prev = w0;
    }
    CHECK(prev < 0.01f);
}

TEST_CASE("codes interpolate with the weights", "[gui][map]") {
    const std::vector<float> codes = {1, 2, 3, 4, 5, 6};   // 3 codes of dim 2
    MapWeights w{{0, 2}, {0.25f, 0.75f}};
    auto c = interpolate_codes(codes, 2, w);
    CHECK(c[0] == Approx(0.25f * 1 + 0.75f * 5));
    CHECK(c[1] == Approx(0.25f * 2 + 0.75f * 6));
    CHECK(default_bandwidth(1) == Approx(0.2f));
    CHECK(default_bandwidth(10000) == Approx(0.03f));
}
