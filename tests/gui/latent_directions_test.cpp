#include "app/gui/latent_directions.h"

#include "core/style/style_code.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fs::gui;

namespace {
// A PCA of random codes: means near 0, spreads near 1.
fs::analysis::Pca random_pca() {
    std::mt19937 rng(3);
    std::normal_distribution<float> g(0.0f, 0.1f);
    const int n = 20, d = fs::style::kStyleCodeDim;
    std::vector<float> x(static_cast<size_t>(n * d));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j) x[static_cast<size_t>(i * d + j)] = (j < d / 2 ? 0.0f : 1.0f) + g(rng);
    auto pca = fs::analysis::fit_pca(x.data(), n, d, kLatentSliders);
    REQUIRE(pca.ok());
    return *pca;
}
}  // namespace

TEST_CASE("sliders at 0 are no edit", "[gui][latent]") {
    const auto pca = random_pca();
    std::array<float, kLatentSliders> s{};
    CHECK(sliders_to_edit(pca, s).identity());
    s[0] = 1.0f;
    CHECK(sliders_to_edit(fs::analysis::Pca{}, s).identity());   // no PCA yet
}

TEST_CASE("one slider moves the latent mean along its direction and scales the spread", "[gui][latent]") {
    const auto pca = random_pca();
    const int half = fs::style::kStyleCodeDim / 2;
    std::array<float, kLatentSliders> s{};
    s[1] = 2.0f;
    const auto e = sliders_to_edit(pca, s);
    REQUIRE(e.offset.size() == static_cast<size_t>(half));
    REQUIRE(e.scale.size() == static_cast<size_t>(half));
    const double sd = std::sqrt(pca.explained_variance[1]);
    for (int d = 0; d < half; ++d) {
        CHECK(e.offset[static_cast<size_t>(d)] == Approx(2.0 * sd * pca.components[static_cast<size_t>(pca.dim + d)]).margin(1e-6));
        const double want = (pca.mean[static_cast<size_t>(half + d)] + 2.0 * sd * pca.components[static_cast<size_t>(pca.dim + half + d)]) /
                            pca.mean[static_cast<size_t>(half + d)];
        CHECK(e.scale[static_cast<size_t>(d)] == Approx(std::clamp(want, 0.25, 4.0)).margin(1e-5));
    }
    // Opposite slider, opposite offset.
    s[1] = -2.0f;
    const auto neg = sliders_to_edit(pca, s);
    for (int d = 0; d < half; ++d) CHECK(neg.offset[static_cast<size_t>(d)] == Approx(-e.offset[static_cast<size_t>(d)]).margin(1e-6));
}
