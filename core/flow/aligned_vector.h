// The flow's numeric buffers: std::vector with Eigen's aligned allocator (32 bytes with
// AVX). Eigen's vectorised reductions and matrix-vector products start at the first aligned
// element, so in a buffer of unknown alignment the order of a sum, and the result's last
// bits, would depend on where the heap put it. Every buffer the kernels read is one of these.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace fs::flow {

template <class T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

}  // namespace fs::flow
