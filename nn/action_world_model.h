#pragma once
// The action-world model: one decoder over the shared vocabulary plus the continuous Action Transformer head.
// One forward over a mixed batch of VLA and WM samples returns
//   L = CE(action tokens) + CE(image tokens) + alpha * L1(continuous chunk)
// with the counts behind each term.
#include <memory>
#include <vector>

#include "core/rng.h"
#include "nn/action_head.h"
#include "nn/decoder.h"

namespace rynn::nn {

struct ActionWorldModelConfig {
  DecoderConfig decoder;
  ActionHeadConfig head;   // head.d_model is taken from decoder.d_model
  bool use_head = true;    // false: discrete actions only
  float alpha = 10.0f;     // weight of the L1 term
  bool head_mse = false;   // the chunk term is the mean squared error instead of L1 (model.head_loss: mse; not in the paper)
  float z_loss = 1e-5f;
  float image_class_weight = 0.04f;  // CE class weight on image-code ids (reference); 1 elsewhere
  int64_t image_id_lo = 0, image_id_hi = 0;  // image-code ids [lo, hi); empty range: no class weights
  int64_t text_id_lo = 0, text_id_hi = 0;    // text ids [lo, hi): the prompt positions pooled for a head with text
  // >= 0 (model.head_context: act_start; not in the paper): the head's context also holds the first action
  // block's start token, which must follow the prefix (ids[b][prefix_len[b]] == act_start_id). Its decoder state
  // sees the prefix and itself under either mask, the same in training and at inference, and the discrete CE
  // trains it to predict the chunk's first action token. -1: the prefix alone (the reference).
  int64_t act_start_id = -1;
};

// Labels are aligned with ids (HF convention): labels[b][t] is the target of the logits at t-1.
struct ActionWorldModelBatch {
  Tensor ids;        // I64 (B, T)
  Tensor labels;     // I64 (B, T), -100 = unsupervised
  Tensor loss_kind;  // I64 (B, T), aligned with labels: 0 none, 1 action CE, 2 image CE
  Tensor mask;       // u8 (B, T, T)
  Tensor positions;  // I64 (B, T) or undefined (0..T-1)
  std::vector<int64_t> prefix_len;  // per sample: context length for the head; 0 = no continuous target (WM)
  Tensor actions;    // F32 (B, K, D) continuous targets in normalised space (rows with prefix_len 0 ignored)
  Tensor state;      // F32 (B, S) normalised state; read only by a head with state_dim > 0 (may be undefined else)
};

struct ActionWorldModelLosses {
  Tensor total, action_ce, image_ce, l1;  // scalars (0 when the count is 0); l1 is the MSE when head_mse
  int64_t action_tokens = 0, image_tokens = 0, l1_samples = 0;
  // The L1 of the continuous chunk per action dimension (D values; empty without samples): mean over the l1_samples
  // rows and K steps of |pred - target|, for the log (their mean is l1 unless head_mse). Not differentiated.
  std::vector<double> l1_dim;
};

class ActionWorldModel : public Module {
 public:
  ActionWorldModel(const ActionWorldModelConfig& cfg, Rng& rng);
  ActionWorldModelLosses forward(const ActionWorldModelBatch& batch, Rng& drop_rng) const;
  // Continuous chunk (B, K, D) for prompts whose context is the whole of `ids` (B, T) under `mask`; state (B, S)
  // exactly when the head has state_dim > 0. With act_start_id >= 0 the prompt ends with that token:
  // ids[b][prefix_len[b]] == act_start_id, and the head reads prefix_len[b] + 1 positions.
  Tensor predict_actions(const Tensor& ids, const Tensor& mask, const std::vector<int64_t>& prefix_len, Rng& rng,
                         const Tensor& state = Tensor()) const;
  const ActionWorldModelConfig& config() const { return cfg_; }
  // Weights (n, 1, T) that average the decoder states over the text positions of each row's prefix: 1 / count at
  // positions t < prefix_len[i] with ids[rows[i], t] in [lo, hi), 0 elsewhere (a row without text: all 0).
  // ids (B, T) I64; rows and prefix_len: n entries.
  static Tensor text_pool_weights(const Tensor& ids, const std::vector<int64_t>& rows,
                                  const std::vector<int64_t>& prefix_len, int64_t lo, int64_t hi);

 private:
  ActionWorldModelConfig cfg_;
  Tensor class_weights_;
  // The pooled text (n, d_model) of the selected rows for a head with text, else undefined; hidden (n, T, d).
  Tensor head_text(const Tensor& ids, const std::vector<int64_t>& rows, const std::vector<int64_t>& prefix_len,
                   const Tensor& hidden) const;
  // The head's context lengths: prefix_len, or prefix_len + 1 with the act_start token (checked in ids).
  std::vector<int64_t> head_context(const Tensor& ids, const std::vector<int64_t>& rows,
                                    const std::vector<int64_t>& prefix_len) const;

 public:
  Decoder decoder;  // its parameters keep the HF names ("model.*", "lm_head.*")
  std::unique_ptr<ActionHead> action_head;  // "action_head.*"
};

}  // namespace rynn::nn
