#include "eval/chunk_policy.h"

#include <algorithm>
#include <cmath>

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
  history_.clear();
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
  // Temporal ensembling: add this step's chunk, drop chunks that no longer cover t_.
  Pending p{t_, predict_chunk(obs)};
  ++predictions_;
  check_chunk(p.actions);
  RYNN_CHECK(history_.empty() || history_[0].actions[0].size() == p.actions[0].size()) << "action size changed";
  history_.push_back(std::move(p));
  std::vector<Pending> keep;
  for (auto& h : history_)
    if (h.start + static_cast<int>(h.actions.size()) > t_) keep.push_back(std::move(h));
  history_ = std::move(keep);
  // history_ is in creation order: index 0 is the oldest chunk.
  const size_t d = history_[0].actions[0].size();
  std::vector<double> sum(d, 0.0);
  double wsum = 0;
  for (size_t i = 0; i < history_.size(); ++i) {
    const double w = std::exp(-opt_.ensemble_m * static_cast<double>(i));
    const auto& a = history_[i].actions[t_ - history_[i].start];
    for (size_t j = 0; j < d; ++j) sum[j] += w * a[j];
    wsum += w;
  }
  std::vector<float> out(d);
  for (size_t j = 0; j < d; ++j) out[j] = static_cast<float>(sum[j] / wsum);
  ++t_;
  return out;
}

}  // namespace rynn::eval
