// The flow's own layers, forward, backward and inverse side by side (llm.c style): one
// flow step is x -> ActNorm -> invertible linear -> affine coupling -> y, and the base
// density is a standard normal.
//
// Every layer works on n rows of the 63-wide pose (row-major, row stride 63, standardized
// feature units). "log-det" is log |det dy/dx| of one row. A backward pass takes dL/dy and
// dlogdet = dL/d(log-det of a row), the same for every row (the NLL is a mean over rows);
// it WRITES dx and ADDS into parameter gradients (as kernels.h's backward functions do).
// The inverses read derived weights (exp(-logs), W^-1) that the owner rebuilds after a
// parameter change (invlinear_rebuild, actnorm_inverse_scale).
#pragma once

#include "core/flow/aligned_vector.h"
#include "core/flow/conditioner.h"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fs::flow {

// ---------------------------------------------------------------------------------------
// ActNorm (Glow): y = (x + b) * exp(logs), per channel. b, logs: 63. log-det = sum(logs).
template <class T>
void actnorm_forward(T* y, const T* x, int64_t n, const T* b, const T* logs);
// dx = dy * exp(logs); db += exp(logs) * colsum(dy); dlogs += colsum(dy * y) + n * dlogdet.
// y is the forward's output.
template <class T>
void actnorm_backward(T* dx, T* db, T* dlogs, const T* dy, const T* y, int64_t n, const T* logs, T dlogdet);
// inv_scale (63) = exp(-logs), the inverse's per-channel scale.
template <class T>
void actnorm_inverse_scale(T* inv_scale, const T* logs);
// x = y * inv_scale - b. x may be y.
template <class T>
void actnorm_inverse(T* x, const T* y, int64_t n, const T* b, const T* inv_scale);
// Data-dependent initialisation on n rows x: b = -mean, logs = -log(std + 1e-6), population
// std, so y has zero mean and unit variance per channel.
template <class T>
void actnorm_data_init(T* b, T* logs, const T* x, int64_t n);

// ---------------------------------------------------------------------------------------
// LU-decomposed invertible linear (Glow): y = x W^T with W (63 x 63) = P L U:
//   l (63*62/2): L's entries below the unit diagonal, row by row;
//   u (63*62/2): U's entries above the diagonal, row by row; U's diagonal is
//   sign (63, +-1, a buffer) * exp(logabs (63));
//   perm (63, a buffer of row indices stored as numbers): row i of W is row perm[i] of L U.
// log-det = sum(logabs).
template <class T>
struct InvLinearParams {
    const T* l = nullptr;
    const T* u = nullptr;
    const T* logabs = nullptr;
    const T* sign = nullptr;
    const T* perm = nullptr;
};
// The weights derived from the parameters, rebuilt in double precision.
template <class T>
struct InvLinearWeights {
    AlignedVector<T> W, Winv;   // 63 x 63 row-major, out x in
    std::vector<int> perm;                                 // perm rounded and clamped to 0..62
    double logdet = 0;                                     // sum(logabs)
};
template <class T>
void invlinear_rebuild(InvLinearWeights<T>& w, const InvLinearParams<T>& p);
// A random rotation (QR of a Gaussian matrix), factored into the parameters.
template <class T>
void invlinear_init(Rng& rng, T* l, T* u, T* logabs, T* sign, T* perm);
template <class T>
void invlinear_forward(T* y, const T* x, int64_t n, const InvLinearWeights<T>& w);
// dx = dy W; dW (63 x 63) += dy^T x; dlogabs += n * dlogdet. dW is the dense weight's
// gradient: reduce it over chunks, then invlinear_lu_backward.
template <class T>
void invlinear_backward(T* dx, T* dW, T* dlogabs, const T* dy, const T* x, int64_t n, const InvLinearWeights<T>& w,
                        T dlogdet);
// Adds the dense gradient dW (63 x 63, double) into the factors' gradients dl, du, dlogabs.
template <class T>
void invlinear_lu_backward(T* dl, T* du, T* dlogabs, const double* dW, const InvLinearParams<T>& p,
                           const InvLinearWeights<T>& w);
// x = y W^-1^T. x must not be y.
template <class T>
void invlinear_inverse(T* x, const T* y, int64_t n, const InvLinearWeights<T>& w);

// ---------------------------------------------------------------------------------------
// Affine coupling (Wen et al.'s scale): a row is [a' (31) | a'' (32)]; the conditioner maps
// a' (and the context) to mus (64 per row: mu = mus[0, 32), s = mus[32, 64)); then
//   y = [a'; (a'' + mu) * delta],  delta = sigmoid(s + 2) + 1e-6,  log-det = sum(log delta).
// Adds each row's log-det into logdet (n).
template <class T>
void coupling_forward(T* y, double* logdet, const T* x, const T* mus, int64_t n);
// The coupling's own terms: dx = [dy'; dy'' * delta] (the conditioner's dL/da' is added
// by its backward afterwards) and dmus (n x 64), both written.
template <class T>
void coupling_backward(T* dx, T* dmus, const T* dy, const T* x, const T* mus, int64_t n, T dlogdet);
// In place: h holds y on entry, x on return: a'' = y'' / delta - mu (a' = y' is unchanged,
// which is why the conditioner can be run on h first).
template <class T>
void coupling_inverse(T* h, const T* mus, int64_t n);

// ---------------------------------------------------------------------------------------
// log N(z; 0, I) of one 63-wide row, in double.
template <class T>
double gaussian_log_density(const T* z) {
    constexpr double kLog2Pi = 1.8378770664093453;
    double zz = 0;
    for (int j = 0; j < kD; ++j) zz += double(z[j]) * double(z[j]);
    return -0.5 * zz - 0.5 * kD * kLog2Pi;
}

}  // namespace fs::flow
