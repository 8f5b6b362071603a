#include "eval/chunk_policy.h"

#include <algorithm>

#include "core/check.h"

namespace rynn::eval {

namespace {
void check_chunk(const ActionChunk& c) {
  RYNN_CHECK(!c.empty()) << "predict_chunk returned no actions";
  for (const auto& a : c) RYNN_CHECK(a.size() == c[0].size()) << "chunk rows differ: " << a.size() << " vs " << c[0].size();
}
}  // namespace

void ChunkPolicy::reset() {
  t_ = 0;
  queue_.clear();
  queue_pos_ = queue_limit_ = 0;
  ensemble_.reset();
  reset_model();
}

std::vector<float> ChunkPolicy::act(const sim::Observation& obs) {
  using Mode = ChunkOptions::Mode;
  if (opt_.mode != Mode::kEnsemble) {
    if (queue_pos_ >= queue_limit_) {
      queue_ = predict_chunk(obs);
      ++predictions_;
      check_chunk(queue_);
      const int k = static_cast<int>(queue_.size());
      RYNN_CHECK(opt_.mode == Mode::kOpenLoop || opt_.replan_every >= 1) << "replan_every = " << opt_.replan_every;
      queue_limit_ = opt_.mode == Mode::kOpenLoop ? k : std::min(k, opt_.replan_every);
      queue_pos_ = 0;
    }
    ++t_;
    return queue_[queue_pos_++];
  }
  // Temporal ensembling: add this step's chunk (TemporalEnsemble::add checks it), average what covers t_.
  ensemble_.add(t_, predict_chunk(obs));
  ++predictions_;
  std::vector<float> out = ensemble_.action(t_);
  ++t_;
  return out;
}

}  // namespace rynn::eval
