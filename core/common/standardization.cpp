#include "core/common/standardization.h"

#include <cmath>

namespace fs {

void Standardization::standardize(float* poses, float* controls, int64_t frames) const {
    for (int64_t r = 0; r < frames; ++r) {
        if (poses)
            for (int k = 0; k < kPoseDim; ++k) poses[r * kPoseDim + k] = (poses[r * kPoseDim + k] - pose_mean[k]) / pose_std[k];
        if (controls)
            for (int k = 0; k < kControlDim; ++k)
                controls[r * kControlDim + k] = (controls[r * kControlDim + k] - control_mean[k]) / control_std[k];
    }
}

void Standardization::destandardize(float* poses, float* controls, int64_t frames) const {
    for (int64_t r = 0; r < frames; ++r) {
        if (poses)
            for (int k = 0; k < kPoseDim; ++k) poses[r * kPoseDim + k] = poses[r * kPoseDim + k] * pose_std[k] + pose_mean[k];
        if (controls)
            for (int k = 0; k < kControlDim; ++k)
                controls[r * kControlDim + k] = controls[r * kControlDim + k] * control_std[k] + control_mean[k];
    }
}

Status Standardization::validate(const std::string& path) const {
    struct Part { const char* name; const std::vector<float>* v; size_t n; bool positive; };
    const Part parts[] = {{"pose_mean", &pose_mean, kPoseDim, false},
                          {"pose_std", &pose_std, kPoseDim, true},
                          {"control_mean", &control_mean, kControlDim, false},
                          {"control_std", &control_std, kControlDim, true}};
    for (const auto& p : parts) {
        if (p.v->size() != p.n)
            return file_error(path, std::string("feature statistics: ") + p.name + " has " + std::to_string(p.v->size()) +
                                        " values, expected " + std::to_string(p.n));
        for (size_t i = 0; i < p.n; ++i) {
            const float x = (*p.v)[i];
            if (!std::isfinite(x) || (p.positive && !(x > 0)))
                return file_error(path, std::string("feature statistics: ") + p.name + "[" + std::to_string(i) + "] = " +
                                            std::to_string(x) + " is not " + (p.positive ? "a positive finite number" : "finite"));
        }
    }
    return ok_status();
}

namespace {

void restandardize_part(std::vector<float>& x, int dim, const std::vector<float>& from_mean, const std::vector<float>& from_std,
                        const std::vector<float>& to_mean, const std::vector<float>& to_std) {
    // Per channel x' = x * a + b with a = from_std / to_std, b = (from_mean - to_mean) / to_std.
    std::vector<double> a(static_cast<size_t>(dim)), b(static_cast<size_t>(dim));
    for (int j = 0; j < dim; ++j) {
        a[j] = static_cast<double>(from_std[j]) / to_std[j];
        b[j] = (static_cast<double>(from_mean[j]) - to_mean[j]) / to_std[j];
    }
    const size_t rows = x.size() / static_cast<size_t>(dim);
    for (size_t r = 0; r < rows; ++r)
        for (int j = 0; j < dim; ++j) {
            float& v = x[r * static_cast<size_t>(dim) + static_cast<size_t>(j)];
            v = static_cast<float>(v * a[j] + b[j]);
        }
}

}  // namespace

void restandardize(std::vector<float>& poses, std::vector<float>& controls, const Standardization& from,
                   const Standardization& to) {
    restandardize_part(poses, kPoseDim, from.pose_mean, from.pose_std, to.pose_mean, to.pose_std);
    restandardize_part(controls, kControlDim, from.control_mean, from.control_std, to.control_mean, to.control_std);
}

}  // namespace fs
