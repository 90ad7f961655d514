// The library's style space; what and why in style_space.h.
#include "core/style/style_space.h"

#include "core/features/pose_features.h"
#include "core/style/style_code.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace fs::style {

RootMotion root_motion(const float* controls, int frames) {
    RootMotion r;
    if (frames < 2) return r;
    // control_0 repeats control_1 (no predecessor): frames 1.. only.
    for (int t = 1; t < frames; ++t) {
        r.forward_mps += controls[static_cast<size_t>(t) * kControlDim + 0];
        r.turning_radps += controls[static_cast<size_t>(t) * kControlDim + 2];
    }
    r.forward_mps /= frames - 1;
    r.turning_radps /= frames - 1;
    return r;
}

RootMotion root_motion(const CanonicalMotion& clip) {
    const PoseFeatures f = compute_features(clip);
    return root_motion(f.controls.data(), f.num_frames);
}

Result<RootMotionFit> fit_root_motion(const std::vector<float>& codes, const std::vector<RootMotion>& roots) {
    const int n = static_cast<int>(roots.size()), d = kStyleCodeDim;
    if (n < kMinRootMotionClips)
        return make_error("style space: " + std::to_string(n) + " clips, at least " + std::to_string(kMinRootMotionClips) +
                          " are needed to take out what their root motion explains");
    if (codes.size() != static_cast<size_t>(n) * d)
        return make_error("style space: " + std::to_string(codes.size()) + " code values for " + std::to_string(n) + " clips of " +
                          std::to_string(d));
    for (float v : codes)
        if (!std::isfinite(v)) return make_error("style space: a code holds a non-finite value");
    for (const RootMotion& r : roots)
        if (!std::isfinite(r.forward_mps) || !std::isfinite(r.turning_radps))
            return make_error("style space: a clip's root motion is not finite");

    // Regressors: centred, unit spread; a column without spread carries nothing.
    RootMotionFit fit;
    fit.slopes.assign(static_cast<size_t>(2) * d, 0.0);
    Eigen::MatrixXd x(n, 2);
    for (int i = 0; i < n; ++i) x.row(i) << roots[static_cast<size_t>(i)].forward_mps, roots[static_cast<size_t>(i)].turning_radps;
    for (int k = 0; k < 2; ++k) fit.mean[k] = x.col(k).mean();
    x.rowwise() -= x.colwise().mean();
    Eigen::MatrixXd kept(n, 0);
    std::vector<int> columns;
    for (int k = 0; k < 2; ++k) {
        const double sd = std::sqrt(x.col(k).squaredNorm() / n);
        if (!(sd > 1e-9)) continue;
        fit.scale[k] = sd;
        columns.push_back(k);
        kept.conservativeResize(Eigen::NoChange, kept.cols() + 1);
        kept.col(kept.cols() - 1) = x.col(k) / sd;
    }
    if (columns.empty()) return fit;

    Eigen::MatrixXd y(n, d);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < d; ++j) y(i, j) = codes[static_cast<size_t>(i) * d + j];
    y.rowwise() -= y.colwise().mean();
    // The two scaled columns may still be (nearly) collinear: the orthogonal decomposition
    // gives the minimum-norm fit then.
    const Eigen::MatrixXd beta = kept.completeOrthogonalDecomposition().solve(y);
    for (size_t c = 0; c < columns.size(); ++c)
        for (int j = 0; j < d; ++j) fit.slopes[static_cast<size_t>(columns[c]) * d + j] = beta(static_cast<Eigen::Index>(c), j);
    return fit;
}

std::vector<float> apply_root_motion(const RootMotionFit& fit, const std::vector<float>& codes, const std::vector<RootMotion>& roots) {
    const int d = kStyleCodeDim;
    std::vector<float> out = codes;
    for (size_t i = 0; i < roots.size() && (i + 1) * d <= codes.size(); ++i) {
        const double r[2] = {roots[i].forward_mps, roots[i].turning_radps};
        for (int k = 0; k < 2; ++k) {
            if (fit.scale[k] == 0) continue;
            const double u = (r[k] - fit.mean[k]) / fit.scale[k];
            for (int j = 0; j < d; ++j)
                out[i * d + static_cast<size_t>(j)] = static_cast<float>(out[i * d + static_cast<size_t>(j)] - u * fit.slopes[static_cast<size_t>(k) * d + j]);
        }
    }
    return out;
}

Result<std::vector<float>> remove_root_motion(const std::vector<float>& codes, const std::vector<RootMotion>& roots) {
    auto fit = fit_root_motion(codes, roots);
    if (!fit) return fit.error();
    return apply_root_motion(*fit, codes, roots);
}

Result<std::vector<float>> library_style_space(const std::vector<float>& codes, const std::vector<RootMotion>& roots) {
    if (roots.size() < static_cast<size_t>(kMinRootMotionClips) && codes.size() == roots.size() * kStyleCodeDim) return codes;
    return remove_root_motion(codes, roots);
}

}  // namespace fs::style
