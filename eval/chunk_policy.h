#pragma once
// Executing action chunks with a one-action-per-call sim::Policy.
// A model predicts K future actions at once (K x D); ChunkPolicy asks its predict_chunk() when needed and
// returns one action per act() call:
//  - kOpenLoop: predict, execute all K actions, predict again (re-plan every K steps);
//  - kReplan:   predict, execute the first `replan_every` (n <= K) actions, predict again;
//  - kEnsemble: ACT temporal ensembling (sim/temporal_ensemble.h): predict at EVERY step, average the
//               predictions for the step, m = ensemble_m (0.01 as in ACT).
#include <functional>
#include <vector>

#include "sim/policy.h"
#include "sim/temporal_ensemble.h"

namespace rynn::eval {

using ActionChunk = std::vector<std::vector<float>>;  // (K, D): chunk[j] is the action for step t + j

struct ChunkOptions {
  enum class Mode { kOpenLoop, kReplan, kEnsemble };
  Mode mode = Mode::kOpenLoop;
  int replan_every = 1;      // kReplan: actions executed from each chunk
  double ensemble_m = 0.01;  // kEnsemble: weight decay over chunk age (ACT's m)
};

class ChunkPolicy : public sim::Policy {
 public:
  explicit ChunkPolicy(ChunkOptions opt = {}) : opt_(opt), ensemble_(opt.ensemble_m) {}
  void reset() override;
  std::vector<float> act(const sim::Observation& obs) final;
  int predictions() const { return predictions_; }  // predict_chunk calls since construction

 protected:
  // K >= 1 actions of the same dimension D for the steps starting now.
  virtual ActionChunk predict_chunk(const sim::Observation& obs) = 0;
  virtual void reset_model() {}

 private:
  ChunkOptions opt_;
  int t_ = 0;  // steps since reset
  ActionChunk queue_;  // open-loop / replan: actions still to execute
  int queue_pos_ = 0, queue_limit_ = 0;
  sim::TemporalEnsemble ensemble_;  // ensemble: chunks that still cover some step >= t_
  int predictions_ = 0;
};

// A ChunkPolicy from a callback (what tests and simple wrappers use).
class CallbackChunkPolicy : public ChunkPolicy {
 public:
  using Predict = std::function<ActionChunk(const sim::Observation&)>;
  CallbackChunkPolicy(Predict predict, ChunkOptions opt = {}) : ChunkPolicy(opt), predict_(std::move(predict)) {}

 protected:
  ActionChunk predict_chunk(const sim::Observation& obs) override { return predict_(obs); }

 private:
  Predict predict_;
};

}  // namespace rynn::eval
