#include "core/ops/row_math.h"

#include <Eigen/Core>
#include <algorithm>
#include <limits>

namespace rynn {

namespace {
constexpr int kLanes = 16;
using Chunk = Eigen::Array<float, kLanes, 1>;
using CMap = Eigen::Map<const Chunk, Eigen::Unaligned>;
}  // namespace

void exp_shift(const float* x, float shift, float scale, float* y, int64_t n) {
  int64_t j = 0;
  for (; j + kLanes <= n; j += kLanes) {
    Chunk c = ((CMap(x + j) - shift).exp() * scale).eval();
    std::copy(c.data(), c.data() + kLanes, y + j);
  }
  if (j < n) {  // the tail goes through the same vector exp, padded
    float buf[kLanes];
    int64_t r = n - j;
    for (int k = 0; k < kLanes; ++k) buf[k] = k < r ? x[j + k] : shift;
    Chunk c = ((CMap(buf) - shift).exp() * scale).eval();
    std::copy(c.data(), c.data() + r, y + j);
  }
}

double sum_f64(const float* x, int64_t n) {
  double lane[kLanes] = {};
  int64_t j = 0;
  for (; j + kLanes <= n; j += kLanes)
    for (int k = 0; k < kLanes; ++k) lane[k] += (double)x[j + k];
  for (int k = 0; j + k < n; ++k) lane[k] += (double)x[j + k];
  double s = 0;
  for (int k = 0; k < kLanes; ++k) s += lane[k];
  return s;
}

float max_f32(const float* x, int64_t n) {
  float m = -std::numeric_limits<float>::infinity();
  for (int64_t j = 0; j < n; ++j) m = std::max(m, x[j]);
  return m;
}

}  // namespace rynn
