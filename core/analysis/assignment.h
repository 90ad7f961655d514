// The assignment of least total cost: row i goes to column out[i], each column taken once,
// minimizing sum_i cost(i, out[i]) (the Hungarian method, O(n^3)), like
// scipy.optimize.linear_sum_assignment on a square matrix.
//
// cost: n x n doubles, row-major. Owns nothing past the call.
#pragma once

#include "core/common/error.h"

#include <vector>

namespace fs::analysis {

// Errors: n < 1 or a non-finite cost.
Result<std::vector<int>> min_cost_assignment(const double* cost, int n);

}  // namespace fs::analysis
