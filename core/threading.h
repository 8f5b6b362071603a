#pragma once
// Thread count for OpenMP loops and Eigen's GEMM (one knob for both).
namespace rynn {
void set_num_threads(int n);  // n <= 0: all cores
int num_threads();
}  // namespace rynn
