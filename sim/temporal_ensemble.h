#pragma once
// ACT's temporal ensembling of action chunks (Zhao et al. 2023): a chunk is predicted at every step; the action
// for step t averages the predictions made for t by all chunks still covering t, chunk i (i = 0 the oldest)
// weighted w_i = exp(-m * i), the weights normalised to sum 1 (ACT: m = 0.01, nearly uniform).
// Used by eval::ChunkPolicy and by train::ModelPolicy (eval.ensemble).
#include <vector>

namespace rynn::sim {

class TemporalEnsemble {
 public:
  explicit TemporalEnsemble(double m = 0.01) : m_(m) {}
  void reset() { pending_.clear(); }
  // chunk (K, D), chunk[j] the action for step t + j; t must not decrease between calls; all rows one D.
  void add(int t, std::vector<std::vector<float>> chunk);
  // The ensembled action for step t (D values): at least one chunk added must cover t. Chunks that end before
  // t are dropped.
  std::vector<float> action(int t);

 private:
  struct Chunk {
    int start = 0;
    std::vector<std::vector<float>> actions;
  };
  double m_;
  std::vector<Chunk> pending_;  // creation order: index 0 the oldest
};

}  // namespace rynn::sim
