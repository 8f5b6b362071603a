#include "train/model_policy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "core/autograd.h"
#include "core/check.h"
#include "data/preprocess.h"
#include "nn/action_decoding.h"
#include "tokenizers/mask.h"

namespace rynn::train {

nn::DecodeMode decode_mode(const RunConfig& cfg, const std::string& name) {
  if (name.empty()) return cfg.sequence.action_mask ? nn::DecodeMode::Parallel : nn::DecodeMode::Causal;
  if (name == "parallel") return nn::DecodeMode::Parallel;
  if (name == "causal") return nn::DecodeMode::Causal;
  throw_error("discrete decoding must be parallel or causal, got '", name, "'");
}

const char* decode_mode_name(nn::DecodeMode m) {
  switch (m) {
    case nn::DecodeMode::Parallel: return "parallel";
    case nn::DecodeMode::BlockByBlock: return "block_by_block";
    case nn::DecodeMode::Causal: return "causal";
  }
  return "?";
}

namespace {
tok::Frame encode_frame(const LoadedRun& run, const sim::Observation& obs, bool episode_frames) {
  const int size = (int)run.cfg.data.image_size;
  const PolicyPixels px = policy_pixels(run.cfg, obs, episode_frames);
  tok::Frame f;
  f.front = run.tok.image->encode({px.front.data(), size, size, 3});
  if (!px.wrist.empty()) f.wrist = run.tok.image->encode({px.wrist.data(), size, size, 3});
  return f;
}
}  // namespace

PolicyPixels policy_pixels(const RunConfig& cfg, const sim::Observation& obs, bool episode_frames) {
  const int size = (int)cfg.data.image_size;
  if (episode_frames) {
    RYNN_CHECK(obs.height == size && obs.width == size)
        << "episode frames are " << obs.height << "x" << obs.width << ", data.image_size is " << size;
  }
  PolicyPixels px;
  px.front = data::crop_resize_frame(obs.front, obs.height, obs.width, episode_frames ? data::CropBox{} : cfg.data.crop,
                                     size, size);
  if (cfg.sequence.wrist) px.wrist = data::crop_resize_frame(obs.wrist, obs.height, obs.width, {}, size, size);
  return px;
}

std::vector<float> gripper_levels(const std::vector<data::Episode>& eps, const std::vector<int64_t>& ids) {
  std::set<int64_t> seen;  // in 1e-4 units
  for (int64_t e : ids) {
    const data::Episode& ep = eps.at(e);
    if (ep.action_dim != 7) return {};
    for (size_t t = 6; t < ep.actions.size(); t += 7) {
      seen.insert(std::llround(ep.actions[t] * 1e4));
      if (seen.size() > 8) return {};
    }
  }
  std::vector<float> out;
  for (int64_t q : seen) out.push_back(static_cast<float>(q * 1e-4));
  return out;
}

float snap_gripper(float v, const std::vector<float>& levels) {
  if (levels.empty()) return v > 0 ? 1.0f : -1.0f;
  float best = levels[0];
  for (float l : levels)
    if (std::fabs(v - l) < std::fabs(v - best)) best = l;
  return best;
}

ModelPolicy::ModelPolicy(const LoadedRun& run, const std::string& instruction, ModelPolicyOptions opt)
    : run_(run), opt_(std::move(opt)), decode_(decode_mode(run.cfg, opt_.decode)), ensemble_(std::max(0.0, opt_.ensemble)) {
  if (opt_.head.empty()) opt_.head = run.cfg.model.head;
  if (opt_.ensemble >= 0 && opt_.replan > 0)
    throw_error("temporal ensembling (ensemble ", opt_.ensemble, ") predicts every step: replan must be 0, got ", opt_.replan);
  prompt_ = run.tok.prompt_ids(opt_.blind ? "" : instruction);
}

void ModelPolicy::reset() {
  history_.clear();
  queue_.clear();
  since_plan_ = 0;
  t_ = 0;
  ensemble_.reset();
}

std::vector<std::vector<float>> ModelPolicy::predict_chunk(const sim::Observation& obs, bool snap) {
  auto t0 = std::chrono::steady_clock::now();
  const RunConfig& cfg = run_.cfg;
  history_.push_back(encode_frame(run_, obs, opt_.episode_frames));
  while ((int64_t)history_.size() > cfg.sequence.history) history_.pop_front();

  const int D = run_.tok.action_bins->dim();
  const int K = (int)cfg.sequence.chunk;
  tok::VlaInput in;
  in.prompt = prompt_;
  in.state = obs.state;
  in.frames.assign(history_.begin(), history_.end());
  in.actions.assign((size_t)K * D, 0.0f);  // placeholders: only the prefix before the first action block is used
  tok::Sample s = run_.tok.builder->build_vla(in);
  const int64_t P = s.prefix_len;
  std::vector<int64_t> ids(s.ids.begin(), s.ids.begin() + P);
  Tensor tid = Tensor::from_i64(ids, {1, P});
  std::vector<std::vector<float>> chunk;
  NoGradGuard ng;
  if (opt_.head == "discrete") {
    nn::ActionDecodeSpec spec;
    spec.blocks = K;
    spec.dims = D;
    spec.start_id = run_.tok.vocab->special(tok::Special::kActStart);
    spec.end_id = run_.tok.vocab->special(tok::Special::kActEnd);
    const auto& r = run_.tok.vocab->range(tok::RangeKind::kActionBin);
    spec.value_lo = r.begin;
    spec.value_hi = r.end;
    // Under the mask the run was trained with (a causal model never saw a block without its predecessors).
    auto res = nn::decode_actions(run_.model->decoder, tid, spec, decode_, true);
    auto toks = res.tokens.to_vector_i64();
    for (int k = 0; k < K; ++k) {
      std::vector<int32_t> bins(D);
      for (int d = 0; d < D; ++d) bins[d] = run_.tok.vocab->action_bin_of((int32_t)toks[k * D + d]);
      chunk.push_back(run_.tok.action_bins->decode(bins.data()));
    }
  } else {
    // A head that reads the first action block's start token too gets it after the prefix (s.ids[P]).
    const int64_t C = P + (run_.model->config().act_start_id >= 0 ? 1 : 0);
    if (C > P) tid = Tensor::from_i64(std::vector<int64_t>(s.ids.begin(), s.ids.begin() + C), {1, C});
    Tensor mask = Tensor::from_u8(tok::causal_mask((int32_t)C), {1, C, C});
    Rng rng(0);
    Tensor state;  // (1, S) for a head that takes the state (model.head_state)
    if (run_.model->config().head.state_dim > 0)
      state = Tensor::from(s.state, {1, (int64_t)s.state.size()});
    Tensor a = run_.model->predict_actions(tid, mask, {P}, rng, state).contiguous();  // (1, K, D) normalised
    const float* p = a.data();
    for (int k = 0; k < K; ++k) {
      std::vector<float> v(D);
      for (int d = 0; d < D; ++d) v[d] = (float)run_.tok.action_bins->unnormalise(std::clamp(p[k * D + d], -1.0f, 1.0f), d);
      chunk.push_back(v);
    }
  }
  // The gripper takes one of a few commands: LIBERO's binary one, or the levels the demos used.
  if (D == 7 && snap)
    for (auto& v : chunk) v[6] = snap_gripper(v[6], opt_.gripper_levels);
  model_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++chunks_;
  return chunk;
}

std::vector<float> ModelPolicy::act(const sim::Observation& obs) {
  if (opt_.ensemble >= 0) {
    // A chunk every step, its gripper left continuous so the average can be snapped once.
    ensemble_.add(t_, predict_chunk(obs, false));
    std::vector<float> a = ensemble_.action(t_++);
    if (a.size() == 7) a[6] = snap_gripper(a[6], opt_.gripper_levels);
    return a;
  }
  if (queue_.empty() || (opt_.replan > 0 && since_plan_ >= opt_.replan)) {
    auto c = predict_chunk(obs);
    queue_.assign(c.begin(), c.end());
    since_plan_ = 0;
  } else {
    // Keep the frame history current even while executing a chunk open-loop.
    history_.push_back(encode_frame(run_, obs, opt_.episode_frames));
    while ((int64_t)history_.size() > run_.cfg.sequence.history) history_.pop_front();
  }
  std::vector<float> a = queue_.front();
  queue_.pop_front();
  ++since_plan_;
  return a;
}

}  // namespace rynn::train
