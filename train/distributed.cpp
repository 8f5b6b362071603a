#include "train/distributed.h"

#include <cstdlib>
#include <cstring>

#include "core/check.h"

#ifdef RYNN_HAVE_MPI
#include <mpi.h>
#endif

namespace rynn::train {

Distributed& Distributed::get() {
  static Distributed d;
  return d;
}

Distributed::Distributed() {
#ifdef RYNN_HAVE_MPI
  bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (launched) {
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &world_);
    mpi_ = true;
  }
#endif
}

Distributed::~Distributed() {
#ifdef RYNN_HAVE_MPI
  if (mpi_) {
    int fin = 0;
    MPI_Finalized(&fin);
    if (!fin) MPI_Finalize();
  }
#endif
}

void Distributed::allreduce_sum(std::vector<double>& v) const {
#ifdef RYNN_HAVE_MPI
  if (mpi_ && world_ > 1) MPI_Allreduce(MPI_IN_PLACE, v.data(), (int)v.size(), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
#endif
  (void)v;
}

void Distributed::allreduce_sum(std::vector<Tensor>& grads) const {
#ifdef RYNN_HAVE_MPI
  if (!mpi_ || world_ == 1) return;
  int64_t n = 0;
  for (auto& g : grads) n += g.numel();
  std::vector<float> buf(n);
  int64_t off = 0;
  for (auto& g : grads) {
    RYNN_CHECK(g.is_contiguous()) << "allreduce: gradients must be contiguous";
    std::memcpy(buf.data() + off, g.data(), g.numel() * 4);
    off += g.numel();
  }
  MPI_Allreduce(MPI_IN_PLACE, buf.data(), (int)n, MPI_FLOAT, MPI_SUM, MPI_COMM_WORLD);
  off = 0;
  for (auto& g : grads) {
    std::memcpy(g.data(), buf.data() + off, g.numel() * 4);
    off += g.numel();
  }
#endif
  (void)grads;
}

void Distributed::barrier() const {
#ifdef RYNN_HAVE_MPI
  if (mpi_ && world_ > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

}  // namespace rynn::train
