#pragma once
// Open-loop action error: the chunk a policy predicts from a recorded observation history, against the chunk
// the demonstration recorded there. It separates "the model does not fit its data" (large error on training
// episodes) from "it fits but drifts in closed loop" (small error, low success).
//   For each episode and every `stride`-th t with t + K <= T (and t < until when set): a fresh predictor sees the observations
//   max(0, t-M+1) .. t in order (frames and the state of each step); its last K x D chunk is compared with
//   actions t .. t+K-1 in the normalised [-1, 1] action space of `bins`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "data/episode.h"
#include "sim/observation.h"
#include "tokenizers/bins.h"
#include "train/model_policy.h"

namespace rynn::train {

// The stride `rynn eval --open-loop` compares at (written into report.json with the numbers).
constexpr int64_t kOpenLoopStride = 5;

// One compared chunk, kept when OpenLoopOptions::keep_chunks: raw (unnormalised) K x D values.
struct ChunkRecord {
  int64_t episode = 0, t = 0;
  std::vector<std::vector<float>> pred, truth;
};

struct OpenLoopStats {
  int64_t stride = 0;               // every stride-th step of each episode
  int64_t until = 0;                // only chunks starting before this step (0: the whole episode)
  int64_t chunks = 0;               // predictions compared
  std::vector<double> l1_per_dim;   // (D) mean |pred - truth|, normalised units, over chunks x K
  double l1 = 0;                    // mean over dims
  double l1_first = 0;              // mean over dims of the chunk's first action only
  double gripper_agree = 0;         // fraction of the K x chunks gripper commands equal to the recorded one, both
                                    // snapped to OpenLoopOptions::gripper_levels (empty: by sign) (D = 7)
  std::vector<ChunkRecord> records; // every compared chunk, in order, when OpenLoopOptions::keep_chunks
};

// One chunk predictor: called with the history's observations in order, the last call's K x D raw chunk counts.
using ChunkPredictor = std::function<std::vector<std::vector<float>>(const sim::Observation&)>;

struct OpenLoopOptions {
  int64_t chunk = 5;     // K
  int64_t history = 2;   // M
  int64_t stride = 5;
  int64_t until = 0;     // compare chunks starting at t < until only (0: every t); the first steps are where
                         // tasks that share a scene differ by their instruction alone
  bool wrist = true;     // fill Observation::wrist
  std::vector<float> gripper_levels;  // the commands gripper_agree tells apart (snap_gripper; empty: -1 / +1 by sign)
  bool keep_chunks = false;           // fill OpenLoopStats::records
};

// make(e) returns a fresh predictor (empty history) for episode e; called once per compared chunk.
OpenLoopStats open_loop_error(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids,
                              const tok::BinTokenizer& bins, const OpenLoopOptions& opt,
                              const std::function<ChunkPredictor(const data::Episode&)>& make);

// The same comparison for a predictor that sees nothing: at step t of any episode it emits, per chunk step k and
// dim d, the median over the `reference` episodes (the training split) of their normalised action t+k (episodes
// too short for t+k left out; none left: the last step any has). A policy whose error is no lower than this has
// learnt the average trajectory only, neither the scene nor the instruction.
OpenLoopStats median_trajectory_error(const std::vector<data::Episode>& eps, const std::vector<int64_t>& reference,
                                    const std::vector<int64_t>& ids, const tok::BinTokenizer& bins,
                                    const OpenLoopOptions& opt);

// The options of a trained run's comparison: K, M and wrist of its config, with stride, until and the gripper
// levels its policy snaps to (ModelPolicyOptions::gripper_levels; empty: by sign).
OpenLoopOptions open_loop_options(const LoadedRun& run, int64_t stride, int64_t until,
                                  const std::vector<float>& gripper_levels);

// A trained run's policy (opt: its head and blind setting; replan is not used), K, M and wrist of its config.
OpenLoopStats open_loop_actions(const LoadedRun& run, const std::vector<data::Episode>& eps,
                                const std::vector<int64_t>& ids, int64_t stride, const ModelPolicyOptions& opt = {},
                                int64_t until = 0, bool keep_chunks = false);
nlohmann::json open_loop_json(const OpenLoopStats& s);

// Up to n of ids, taken in turn from each instruction (first-seen order; ids in their order within one), so a
// run over several tasks compares every task rather than the first task's episodes only.
std::vector<int64_t> spread_over_instructions(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids,
                                              int64_t n);

// The observation of step t of a recorded episode (frames as stored, state; wrist only when asked).
sim::Observation observation_at(const data::Episode& e, int64_t t, bool wrist);

}  // namespace rynn::train
