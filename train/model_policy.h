#pragma once
// A trained run as a sim::Policy: each call to act() returns the next action of the current chunk; a new chunk
// is predicted from the observation when the chunk is used up (open loop) or every `replan` steps, or at every
// step with ACT's temporal ensembling (`ensemble` >= 0, sim/temporal_ensemble.h; the gripper snapped after the
// average).
// Continuous head: one forward over the prompt (text, state, M frames), the Action Transformer emits K x D in
// normalised space, mapped back with the run's action statistics. Discrete head: K action blocks decoded
// greedily, in parallel under the action mask, or block by block under the causal mask when the run was trained
// with it (sequence.action_mask: false); bins mapped to their centres.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "nn/action_decoding.h"
#include "sim/policy.h"
#include "sim/temporal_ensemble.h"
#include "train/trainer.h"

namespace rynn::train {

const char* decode_mode_name(nn::DecodeMode m);  // "parallel", "block_by_block", "causal"

struct ModelPolicyOptions {
  std::string head;        // "continuous" | "discrete" | "" (the run's model.head)
  int64_t replan = 0;      // 0: execute each chunk to its end
  bool blind = false;      // instruction text blanked (the instruction-blind ablation)
  std::string decode;      // discrete head: "" (the run's, see decode_mode), "parallel" or "causal"
  // 7-D arm actions: the gripper command (dimension 6) is snapped to the nearest of these raw values; empty:
  // LIBERO's binary command, -1 or +1 by sign. See gripper_levels.
  std::vector<float> gripper_levels;
  // The observations hold a run's episode frames (train::load_episodes: already cropped to data.crop and at
  // data.image_size), as the open-loop error feeds them, not camera frames: they are encoded as they are.
  bool episode_frames = false;
  double ensemble = -1;  // >= 0: temporal ensembling with weight decay m (replan must be 0); < 0: off
};
// The front and wrist pixels (data.image_size square; wrist empty unless sequence.wrist) a policy encodes: camera
// frames are cropped to data.crop and resized as train::load_episodes does; episode frames are used as they are.
struct PolicyPixels {
  std::vector<uint8_t> front, wrist;
};
PolicyPixels policy_pixels(const RunConfig& cfg, const sim::Observation& obs, bool episode_frames);
// The gripper commands (action dimension 6) the episodes `ids` use, sorted, when there are at most 8 distinct
// values (to 1e-4): the scripted experts of rynn's sim use -1 open, 0 half open (the drawer handle), +1 closed,
// where the LIBERO binary -1 / +1 would turn every half-open step into open or closed by the sign of noise.
// Empty (so: binary) when the actions are not 7-D or take more values (a continuous teleoperated gripper).
std::vector<float> gripper_levels(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids);
// v snapped to the nearest of `levels` (ties: the lower); levels empty: +1 when v > 0, else -1.
float snap_gripper(float v, const std::vector<float>& levels);
// The decoding of a discrete-head policy. `name` "": the run's own, all blocks at once under the action mask
// (Parallel), or one block after another, each seeing the earlier ones, when the run was trained with the plain
// causal mask (Causal). "parallel" / "causal": forced (a diagnosis: decode a model under another mask than it
// was trained with). rynn::Error otherwise.
nn::DecodeMode decode_mode(const RunConfig& cfg, const std::string& name);

class ModelPolicy : public sim::Policy {
 public:
  ModelPolicy(const LoadedRun& run, const std::string& instruction, ModelPolicyOptions opt = {});
  void reset() override;
  std::vector<float> act(const sim::Observation& obs) override;
  // The chunk (K x D raw actions) the model predicts for an observation history ending at `obs` (appended to
  // the frame history); a 7-D arm's gripper command snapped (snap_gripper) unless `snap` is false.
  std::vector<std::vector<float>> predict_chunk(const sim::Observation& obs, bool snap = true);
  double model_seconds() const { return model_s_; }
  int64_t chunks() const { return chunks_; }

 private:
  const LoadedRun& run_;
  ModelPolicyOptions opt_;
  nn::DecodeMode decode_;  // resolved once from opt_.decode
  std::vector<int32_t> prompt_;
  std::deque<tok::Frame> history_;
  std::deque<std::vector<float>> queue_;
  int64_t since_plan_ = 0, chunks_ = 0;
  int t_ = 0;                        // steps since reset (ensemble)
  sim::TemporalEnsemble ensemble_;
  double model_s_ = 0;
};

}  // namespace rynn::train
