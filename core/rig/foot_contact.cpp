#include "core/rig/foot_contact.h"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace fs {

double toe_floor(std::vector<double> toe_heights) {
    if (toe_heights.empty()) return std::numeric_limits<double>::quiet_NaN();
    const size_t k = toe_heights.size() / 20;   // 5th percentile
    std::nth_element(toe_heights.begin(), toe_heights.begin() + static_cast<std::ptrdiff_t>(k), toe_heights.end());
    return toe_heights[k];
}

}  // namespace fs
