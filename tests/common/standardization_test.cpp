#include "core/common/standardization.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace {

fs::Standardization some() {
    fs::Standardization s{std::vector<float>(fs::kPoseDim), std::vector<float>(fs::kPoseDim), std::vector<float>(fs::kControlDim),
                          std::vector<float>(fs::kControlDim)};
    for (int k = 0; k < fs::kPoseDim; ++k) {
        s.pose_mean[k] = 0.01f * k - 0.3f;
        s.pose_std[k] = 0.5f + 0.02f * k;
    }
    for (int k = 0; k < fs::kControlDim; ++k) {
        s.control_mean[k] = 0.1f * k;
        s.control_std[k] = 2.0f + k;
    }
    return s;
}

}  // namespace

TEST_CASE("standardize is (x - mean) / std per channel, destandardize its inverse", "[standardization]") {
    const fs::Standardization s = some();
    std::vector<float> poses(2 * fs::kPoseDim), controls(2 * fs::kControlDim);
    for (size_t i = 0; i < poses.size(); ++i) poses[i] = 0.37f * static_cast<float>(i % 11) - 1.f;
    for (size_t i = 0; i < controls.size(); ++i) controls[i] = 1.5f - 0.25f * static_cast<float>(i);
    std::vector<float> p = poses, c = controls;
    s.standardize(p.data(), c.data(), 2);
    CHECK(p[fs::kPoseDim + 5] == (poses[fs::kPoseDim + 5] - s.pose_mean[5]) / s.pose_std[5]);
    CHECK(c[fs::kControlDim + 2] == (controls[fs::kControlDim + 2] - s.control_mean[2]) / s.control_std[2]);
    s.destandardize(p.data(), c.data(), 2);
    for (size_t i = 0; i < p.size(); ++i) CHECK(p[i] == Approx(poses[i]).margin(1e-6));
    for (size_t i = 0; i < c.size(); ++i) CHECK(c[i] == Approx(controls[i]).margin(1e-6));
    // A null part is left alone.
    std::vector<float> q = poses;
    s.standardize(q.data(), nullptr, 2);
    s.destandardize(nullptr, nullptr, 2);
    CHECK(q[0] == (poses[0] - s.pose_mean[0]) / s.pose_std[0]);
}

TEST_CASE("Standardization::validate refuses wrong sizes, non-finite values and std <= 0, naming the file", "[standardization]") {
    CHECK(some().validate("m.fsm").ok());
    fs::Standardization s = some();
    s.control_std.pop_back();
    auto e = s.validate("m.fsm");
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().file == "m.fsm");
    CHECK(e.error().message.find("control_std has 2 values, expected 3") != std::string::npos);
    s = some();
    s.pose_mean[7] = std::numeric_limits<float>::quiet_NaN();
    CHECK_FALSE(s.validate().ok());
    s = some();
    s.pose_std[3] = 0;
    e = s.validate();
    REQUIRE_FALSE(e.ok());
    CHECK(e.error().file.empty());
    CHECK(e.error().message.find("pose_std[3]") != std::string::npos);
    s = some();
    s.control_std[0] = -1;
    CHECK_FALSE(s.validate().ok());
    s = some();
    s.control_mean[1] = std::numeric_limits<float>::infinity();
    CHECK_FALSE(s.validate().ok());
}

TEST_CASE("restandardize maps one standardization into another", "[standardization]") {
    fs::Standardization from{std::vector<float>(63, 1.f), std::vector<float>(63, 2.f), {0.f, 0.f, 0.f}, {1.f, 1.f, 1.f}};
    fs::Standardization to{std::vector<float>(63, 0.f), std::vector<float>(63, 4.f), {1.f, 1.f, 1.f}, {2.f, 2.f, 2.f}};
    std::vector<float> poses(2 * 63, 0.5f), controls(2 * 3, 3.f);
    fs::restandardize(poses, controls, from, to);
    // raw = 0.5 * 2 + 1 = 2 -> (2 - 0) / 4 = 0.5; raw control 3 -> (3 - 1) / 2 = 1.
    CHECK(poses[70] == Approx(0.5f));
    CHECK(controls[4] == Approx(1.f));
    // Identical statistics: unchanged, bit for bit.
    std::vector<float> p2 = poses, c2 = controls;
    fs::restandardize(p2, c2, to, to);
    CHECK(p2 == poses);
    CHECK(c2 == controls);
}
