#include "sim/temporal_ensemble.h"

#include <cmath>

#include "core/check.h"

namespace rynn::sim {

void TemporalEnsemble::add(int t, std::vector<std::vector<float>> chunk) {
  RYNN_CHECK(!chunk.empty()) << "temporal ensemble: empty chunk";
  for (const auto& a : chunk) RYNN_CHECK(a.size() == chunk[0].size()) << "chunk rows differ: " << a.size() << " vs " << chunk[0].size();
  RYNN_CHECK(pending_.empty() || (pending_.back().start <= t && pending_[0].actions[0].size() == chunk[0].size()))
      << "temporal ensemble: step " << t << " after " << pending_.back().start << ", or the action size changed";
  pending_.push_back({t, std::move(chunk)});
}

std::vector<float> TemporalEnsemble::action(int t) {
  std::vector<Chunk> keep;
  for (auto& c : pending_)
    if (c.start + static_cast<int>(c.actions.size()) > t) keep.push_back(std::move(c));
  pending_ = std::move(keep);
  RYNN_CHECK(!pending_.empty() && pending_.back().start <= t) << "temporal ensemble: no chunk covers step " << t;
  const size_t d = pending_[0].actions[0].size();
  std::vector<double> sum(d, 0.0);
  double wsum = 0;
  for (size_t i = 0; i < pending_.size(); ++i) {
    const double w = std::exp(-m_ * static_cast<double>(i));
    const auto& a = pending_[i].actions[t - pending_[i].start];
    for (size_t j = 0; j < d; ++j) sum[j] += w * a[j];
    wsum += w;
  }
  std::vector<float> out(d);
  for (size_t j = 0; j < d; ++j) out[j] = static_cast<float>(sum[j] / wsum);
  return out;
}

}  // namespace rynn::sim
