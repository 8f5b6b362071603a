#pragma once
// Data parallelism over MPI. Started under `mpirun -np R`, every rank trains on its slice of each global
// batch and gradients are summed across ranks before the optimizer step; rank 0 writes all outputs.
// Without mpirun (or without MPI at build time) this is a single-process no-op.
#include <cstdint>
#include <vector>

#include "core/tensor.h"

namespace rynn::train {

class Distributed {
 public:
  static Distributed& get();  // initialises MPI on first use when launched by mpirun
  int rank() const { return rank_; }
  int world() const { return world_; }
  bool is_root() const { return rank_ == 0; }
  // In-place sums over ranks.
  void allreduce_sum(std::vector<double>& v) const;
  void allreduce_sum(std::vector<Tensor>& grads) const;  // f32 contiguous tensors, one packed buffer
  void barrier() const;  // waits sleeping, not spinning
  ~Distributed();

 private:
  Distributed();
  int rank_ = 0, world_ = 1;
  bool mpi_ = false;
};

}  // namespace rynn::train
