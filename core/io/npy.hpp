#pragma once
// NumPy .npy arrays (format v1/v2/v3, little-endian, C order): float32/64, signed/unsigned ints,
// read into doubles. Used for LLFF poses_bounds.npy and hwf_cxcy.npy.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prism3d::io {

struct NpyArray {
  std::vector<std::size_t> shape;  // empty for a scalar
  std::vector<double> data;        // C order
  std::string dtype;               // the file's descr, e.g. "<f8"

  std::size_t size() const { return data.size(); }
  // Element of a 2-D array.
  double at(std::size_t r, std::size_t c) const { return data[r * shape[1] + c]; }
};

// Throws prism3d::Error naming the file and byte offset; NaN/Inf values are allowed here (the
// caller decides what they mean).
NpyArray read_npy(const std::filesystem::path& path);
// Writes float64 (atomically).
void write_npy(const std::filesystem::path& path, const std::vector<std::size_t>& shape,
               const std::vector<double>& data);

}  // namespace prism3d::io
