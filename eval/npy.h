#pragma once
// NumPy .npy files (format versions 1.0, 2.0, 3.0): little-endian float32 ('<f4') or float64 ('<f8'),
// C order. Anything else (other dtypes, big-endian, Fortran order, a truncated file) is a rynn::Error
// whose message names the file.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rynn::eval {

struct NpyArray {
  std::vector<int64_t> shape;  // row-major, dimension 0 outermost
  std::vector<double> data;    // values widened to double, C order
  bool float32 = false;        // stored dtype was '<f4'
  std::string shape_str() const;  // "(20, 40)"
};

NpyArray read_npy(const std::string& path);
// The same on the bytes of a file; `name` is used in error messages.
NpyArray parse_npy(const std::string& bytes, const std::string& name);

// A rank-2 array as an N x D matrix (rows = samples); other ranks are an error naming the file.
Eigen::MatrixXd read_npy_matrix(const std::string& path);

// Writes a version 1.0 file; `float32` stores '<f4' (values rounded), else '<f8'.
void write_npy(const std::string& path, const std::vector<int64_t>& shape, const std::vector<double>& data,
               bool float32 = false);
void write_npy(const std::string& path, const Eigen::MatrixXd& m, bool float32 = false);

}  // namespace rynn::eval
