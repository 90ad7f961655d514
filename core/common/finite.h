// Finiteness checks of arrays, defined once: every loader, fit and analysis that refuses
// non-finite input asks here. Header-only; owns nothing.
#pragma once

#include "core/common/error.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace fs {

inline bool all_finite(const std::vector<float>& v) {
    return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// x: n rows of d values, row-major (float or double). Fails naming the first non-finite
// value as "<row_name> i holds a non-finite value in column c".
template <class T>
Status check_finite_rows(const T* x, int n, int d, const std::string& row_name) {
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < d; ++c)
            if (!std::isfinite(x[static_cast<size_t>(i) * d + c]))
                return make_error(row_name + " " + std::to_string(i) + " holds a non-finite value in column " + std::to_string(c));
    return ok_status();
}

}  // namespace fs
