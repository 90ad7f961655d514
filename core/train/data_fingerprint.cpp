#include "core/train/data_fingerprint.h"

#include "core/flow/model_file.h"

#include <string_view>

namespace fs::train {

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
