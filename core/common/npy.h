// NumPy .npy files (format 1.0/2.0/3.0, little-endian, C order): the exchange format for
// features, golden tensors and FK dumps.
//
// Supported dtypes: float32 '<f4', float64 '<f8', int64 '<i8', int32 '<i4', uint8 '|u1'.
#pragma once

#include "core/common/error.h"

#include <cstdint>
#include <string>
#include <vector>

namespace fs {

enum class NpyType { F32, F64, I64, I32, U8 };

struct NpyArray {
    NpyType type = NpyType::F32;
    std::vector<int64_t> shape;   // C order
    std::vector<uint8_t> bytes;   // raw little-endian payload

    int64_t size() const;         // product of shape (1 for a 0-d array)
    // Converting copies; integer types convert to floating point and back exactly where
    // the value fits.
    std::vector<float> to_f32() const;
    std::vector<double> to_f64() const;
    std::vector<int64_t> to_i64() const;
};

Result<NpyArray> read_npy(const std::string& path);

// Atomic writes (temp file + rename). `shape` must multiply to data.size().
Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const float* data);
Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const double* data);
Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const int64_t* data);
Status write_npy(const std::string& path, const std::vector<int64_t>& shape, const uint8_t* data);

}  // namespace fs
