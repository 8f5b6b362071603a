#pragma once
// Row kernels whose results depend neither on where the row sits in memory nor on the machine (AVX-512, AVX2, SSE).
// Eigen's dynamic-size vectorised expressions peel the first elements until the destination is aligned and do
// those with the scalar exp, so the same numbers at another address came out different in the last bit; that
// made a resumed run (whose buffers sit elsewhere) drift from an uninterrupted one. These kernels work in fixed
// 16-float chunks from element 0 (the tail is padded into a chunk), so every element takes the same path and
// every sum the same order, wherever the row is. The exp is rynn's own fixed sequence of IEEE operations
// (row_math.cpp), not Eigen's, whose polynomial depends on the vector width.
#include <cstdint>

namespace rynn {

// y[j] = exp(x[j] - shift) * scale for j < n. x and y may be the same buffer.
void exp_shift(const float* x, float shift, float scale, float* y, int64_t n);
// sum of x[0..n) in double, in an order fixed by n alone (16 lanes, then the lanes in order).
double sum_f64(const float* x, int64_t n);
// max of x[0..n) (order does not matter for max; here for symmetry). -inf for n == 0.
float max_f32(const float* x, int64_t n);

}  // namespace rynn
