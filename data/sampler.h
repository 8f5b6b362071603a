#pragma once
// The mixed VLA / world-model sampler: turns tokenized episodes into padded training batches.
//
// Items: VLA (episode e, time t) for every frame t: frames t-M+1..t (fewer at the start of an episode),
// actions a_t..a_{t+K-1} (the last action repeated past the end of the episode); WM (e, t) for t < T-1:
// frame t, action a_t -> frame t+1. Each kind has its own pool, shuffled with a seed per pass; sample i of
// the global stream is WM iff floor((i+1) r) > floor(i r) (r = wm_ratio): an exact ratio, no randomness.
// Optionally the first `early_steps` VLA items of each episode are repeated in the pool (early_repeat copies).
// The stream depends only on (seed, position), so a saved position resumes it exactly, and MPI ranks take
// disjoint slices of the same global batch. A background thread builds batches ahead of the trainer.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/tensor.h"
#include "tokenizers/image_codes.h"
#include "tokenizers/mask.h"
#include "tokenizers/sequence.h"

namespace rynn::data {

// An episode with every frame already encoded by the image tokenizer.
struct TokenizedEpisode {
  std::vector<int32_t> vla_prompt;        // ids of "What action should the robot take to <task>?"
  std::vector<tok::CodeGrid> front, wrist;  // (T) grids; wrist may be empty when unused
  int state_dim = 0, action_dim = 0;
  std::vector<float> state;    // (T, state_dim)
  std::vector<float> actions;  // (T, action_dim)
  int64_t length() const { return (int64_t)front.size(); }
};

struct SamplerConfig {
  double wm_ratio = 0.5;
  int64_t batch = 8;  // global batch
  uint64_t seed = 0;
  tok::MaskKind vla_mask = tok::MaskKind::kAction;
  int rank = 0, world = 1;  // this process takes samples [rank*B/world, (rank+1)*B/world) of each batch
  int prefetch = 2;         // batches built ahead in the background (0: build on the caller's thread)
  std::vector<int32_t> wm_prompt;  // text ids of tok::kWmPrompt
  // VLA items with t < early_steps enter the VLA pool early_repeat times (1: every item once per pass). The first
  // steps of an episode are where only the instruction tells tasks that share a scene apart.
  int64_t early_steps = 0;
  int64_t early_repeat = 1;
};

// A padded batch, ready for the model. Labels are aligned with ids (Hugging Face convention, as the
// samples): labels[i] is the target of the logits at position i-1; loss_kind[i] says which loss.
struct Batch {
  int64_t B = 0, T = 0;
  Tensor ids;          // (B, T) I64, pad id after each sample's end
  Tensor labels;       // (B, T) I64, -100 where unsupervised (and on padding)
  Tensor loss_kind;    // (B, T) I64, tok::LossKind values
  Tensor mask;         // (B, T, T) U8, 1 = may attend
  std::vector<int32_t> length, prefix_len;  // per sample
  std::vector<uint8_t> is_vla;              // per sample
  int64_t chunk = 0, action_dim = 0;
  Tensor action_target;  // (B, chunk, action_dim) F32 in [-1, 1] (WM rows: zeros)
  Tensor state;          // (B, state_dim) F32 normalised state of VLA rows (WM rows: zeros); undefined without state
  int64_t tokens = 0;    // non-pad tokens
  int64_t step = 0;      // index of this batch in the stream
};

struct SamplerPosition {
  int64_t step = 0;  // batches delivered
  nlohmann::json to_json() const { return {{"step", step}}; }
};

class Sampler {
 public:
  // Keeps references to episodes and builder; both must outlive the sampler.
  Sampler(const std::vector<TokenizedEpisode>& episodes, const tok::SequenceBuilder& builder, int32_t pad_id,
          SamplerConfig cfg, SamplerPosition start = {});
  ~Sampler();
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  Batch next();                          // blocks until the next batch is ready
  SamplerPosition position() const;      // of the next batch next() will return
  int64_t vla_items() const { return (int64_t)vla_.size(); }
  int64_t wm_items() const { return (int64_t)wm_.size(); }

  // Sample i of the global stream (for inspection and tests).
  tok::Sample sample(int64_t i) const;
  Batch build(int64_t step) const;  // the batch at `step`, built on the caller's thread

 private:
  struct Item {
    int32_t episode, t;
  };
  Item pick(const std::vector<Item>& pool, int64_t k, uint64_t salt) const;
  void producer();

  const std::vector<TokenizedEpisode>& eps_;
  const tok::SequenceBuilder& builder_;
  int32_t pad_;
  SamplerConfig cfg_;
  std::vector<Item> vla_, wm_;

  int64_t next_step_;  // of the caller
  std::thread worker_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Batch> ready_;
  int64_t produced_ = 0;  // next step the worker builds
  bool stop_ = false;
  std::string worker_error_;
};

}  // namespace rynn::data
