#include "train/distributed.h"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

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

// MPI_Barrier busy-polls in Open MPI: a rank that waits there (a sweep rank whose runs are done, ranks waiting for
// rank 0 to make first-use data) would hold a core at 100% and slow the ranks still working. Test and sleep instead.
void Distributed::barrier() const {
#ifdef RYNN_HAVE_MPI
  if (!mpi_ || world_ <= 1) return;
  MPI_Request req;
  MPI_Ibarrier(MPI_COMM_WORLD, &req);
  int done = 0;
  for (int polls = 0;; ++polls) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (done) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(polls < 100 ? 1 : 20));
  }
#endif
}

}  // namespace rynn::train
