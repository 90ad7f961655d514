// Learning-rate schedules. Steps count optimiser updates from 1.
//
// Noam warm-up as the peer's model.noam_lr (the authors' glow-pytorch schedule):
//   lr = base * min(step / warmup, sqrt(warmup / step)),
// and, unless `decay`, never below base once step > warmup (the authors' setting: base =
// minimum = 1e-4, i.e. a linear warm-up to base, then constant). warmup = 0: constant.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace fs::train {

struct LrSchedule {
    double base = 1e-3;
    int warmup = 0;       // steps; 0 = constant lr
    bool decay = false;   // keep the 1/sqrt(step) decay after warm-up

    double at(int64_t step) const {
        if (warmup <= 0) return base;
        const double s = static_cast<double>(std::max<int64_t>(step, 1));
        const double w = static_cast<double>(warmup);
        double lr = base * std::min(s / w, std::sqrt(w / s));
        if (!decay && s > w) lr = std::max(lr, base);
        return lr;
    }
};

}  // namespace fs::train
