#include "core/eval/foot_sliding.h"

#include "core/eval/motion_check.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace fs::eval {

Result<FootSliding> toe_sliding(const CanonicalMotion& m, const ContactThresholds& contact) {
    const int n = m.num_frames;
    if (Status st = check_motion(m, 2, "toe sliding"); !st) return st.error();
    std::vector<double> heights;
    heights.reserve(2 * static_cast<size_t>(n));
    for (int t = 0; t < n; ++t)
        for (int j : {kToesL, kToesR}) heights.push_back(m.at(t, j).y());
    for (double h : heights)
        if (!std::isfinite(h)) return make_error("toe sliding: a toe position is not finite");
    const double floor = toe_floor(std::move(heights));
    FootSliding out;
    double sum = 0;
    for (int t = 1; t < n; ++t)
        for (int j : {kToesL, kToesR}) {
            const Eigen::Vector3d& p = m.at(t, j);
            const Eigen::Vector3d& q = m.at(t - 1, j);
            const double v = std::hypot(p.x() - q.x(), p.z() - q.z()) * m.fps;
            if (p.y() - floor < contact.height && v < contact.speed) {
                sum += v;
                ++out.contact_frames;
            }
        }
    out.contact_fraction = static_cast<double>(out.contact_frames) / (2.0 * (n - 1));
    out.sliding = out.contact_frames > 0 ? sum / out.contact_frames : 0.0;
    return out;
}

}  // namespace fs::eval
