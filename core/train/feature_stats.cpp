#include "core/train/feature_stats.h"

#include <string_view>

namespace fs::train {

flow::FeatureStats to_feature_stats(const Standardization& s) {
    return flow::FeatureStats{s.pose_mean, s.pose_std, s.control_mean, s.control_std};
}

Standardization to_standardization(const flow::FeatureStats& s) {
    return Standardization{s.pose_mean, s.pose_std, s.control_mean, s.control_std};
}

static void restandardize_part(std::vector<float>& x, int dim, const std::vector<float>& fm, const std::vector<float>& fs_,
                               const std::vector<float>& tm, const std::vector<float>& ts) {
    // Per channel x' = x * a + b with a = from_std / to_std, b = (from_mean - to_mean) / to_std,
    // in double so that a round trip through identical stats is exact.
    std::vector<double> a(static_cast<size_t>(dim)), b(static_cast<size_t>(dim));
    for (int j = 0; j < dim; ++j) {
        a[j] = static_cast<double>(fs_[j]) / ts[j];
        b[j] = (static_cast<double>(fm[j]) - tm[j]) / ts[j];
    }
    const size_t rows = x.size() / static_cast<size_t>(dim);
    for (size_t r = 0; r < rows; ++r)
        for (int j = 0; j < dim; ++j) {
            float& v = x[r * static_cast<size_t>(dim) + static_cast<size_t>(j)];
            v = static_cast<float>(v * a[j] + b[j]);
        }
}

void restandardize(std::vector<float>& poses, std::vector<float>& controls, const Standardization& from,
                   const flow::FeatureStats& to) {
    restandardize_part(poses, kPoseDim, from.pose_mean, from.pose_std, to.pose_mean, to.pose_std);
    restandardize_part(controls, kControlDim, from.control_mean, from.control_std, to.control_mean, to.control_std);
}

uint64_t data_fingerprint(const Dataset& data) {
    auto view = [](const auto& v) {
        return std::string_view(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
    std::string buf;
    buf += view(data.clip_starts);
    buf += view(data.split);
    buf += view(data.stats.pose_mean);
    buf += view(data.stats.pose_std);
    buf += view(data.stats.control_mean);
    buf += view(data.stats.control_std);
    uint64_t h = flow::fnv1a64(buf);
    // Values hashed in place (no copy of the big arrays); combine.
    h ^= flow::fnv1a64(view(data.poses)) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h ^= flow::fnv1a64(view(data.controls)) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    return h;
}

}  // namespace fs::train
