#include "core/train/evaluate.h"

#include "core/common/feature_layout.h"

#include <algorithm>

namespace fs::train {

NllResult mean_nll_per_dim(flow::FlowModel& model, const float* poses, const float* controls,
                           const std::vector<ClipRange>& clips, int batch) {
    const int tau = model.context();
    NllResult r;
    double total = 0;   // sum of -log p over frames
    if (model.config().causal_sequences()) {   // each clip is one sequence
        std::vector<float> z, log_p;
        for (const ClipRange& c : clips) {
            const int n = static_cast<int>(c.end - c.begin);
            if (n <= tau) continue;
            z.resize(static_cast<size_t>(n - tau) * kPoseDim);
            log_p.resize(static_cast<size_t>(n - tau));
            // (n > tau, so encode's checks pass; a failure would leave the NaN of NllResult{})
            if (!model.encode(poses + c.begin * kPoseDim, controls + c.begin * kControlDim, n, z.data(), log_p.data()))
                return NllResult{};
            for (float lp : log_p) total -= lp;
            r.frames += n - tau;
            ++r.clips;
        }
    } else {
        WindowSampler windows(clips, tau + 1);
        for (const ClipRange& c : clips) r.clips += c.end - c.begin > tau;
        BatchBuffer buf;
        std::vector<int64_t> starts;
        for (int64_t i = 0; i < windows.num_windows(); i += batch) {
            const int64_t n = std::min<int64_t>(batch, windows.num_windows() - i);
            starts.resize(static_cast<size_t>(n));
            for (int64_t k = 0; k < n; ++k) starts[static_cast<size_t>(k)] = windows.window_start(i + k);
            buf.gather(poses, controls, starts, tau + 1);
            flow::WindowBatch wb{buf.batch, buf.frames, buf.poses.data(), buf.controls.data()};
            total += model.nll(wb, false) * static_cast<double>(n);
            r.frames += n;
        }
    }
    if (r.frames > 0) r.nll_per_dim = total / (static_cast<double>(r.frames) * kPoseDim);
    return r;
}

}  // namespace fs::train
