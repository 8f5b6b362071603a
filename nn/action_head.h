#pragma once
// Action Transformer head (continuous actions, one forward pass per chunk).
//   hidden (B, T, d_model) final decoder states (after model.norm); prefix_len[b] = number of leading
//   positions that form sample b's context (text, state, images; never action tokens).
//   ctx = in_proj(hidden[:, :Pmax]) (B, Pmax, d_head); queries (Q, d_head) appended -> (B, Pmax + Q, d_head)
//   encoder layers (bidirectional; keys beyond prefix_len[b] are padding and masked out), no positional encoding
//   out = MlpResNet(encoded queries) -> (B, K, D) in normalised [-1, 1] action space.
// Optional (state_dim > 0; not in the paper): the robot state (B, S) in normalised [-1, 1] units enters as one more
// context token, state_proj(state) (B, 1, d_head), placed between the context and the queries; the decoder still
// sees the state as bin tokens. A small model trained from scratch reads the state bins imprecisely
// (docs/RESULTS.md); this gives the head the numbers themselves, as ACT feeds its proprio.
// Optional (text = true; not in the paper): the pooled instruction (B, d_model), the mean of the decoder states
// over the prompt's text positions, enters as text_proj(text) (B, 1, d_head) added to every query: a direct
// path to the instruction, as RT-1 conditions on its instruction embedding (FiLM). Through attention alone the
// small benchmark's model did not read the instruction; with this path it did not either (docs/RESULTS.md).
// Queries: one per chunk step (Q = K, each emits D values, ACT style) or one per action scalar (Q = K*D, each
// emits 1 value, as the reference implementation).
#include <memory>
#include <vector>

#include "core/rng.h"
#include "nn/linear.h"
#include "nn/mlp_resnet.h"
#include "nn/transformer_encoder.h"

namespace rynn::nn {

struct ActionHeadConfig {
  int64_t d_model = 4096;  // decoder width (input)
  int64_t d_head = 1024;
  int64_t layers = 2;
  int64_t heads = 4;
  int64_t ffn = 4096;
  float dropout = 0.1f;
  bool norm_first = false;         // torch TransformerEncoderLayer default: post-norm
  int64_t chunk = 5;               // K
  int64_t action_dim = 7;          // D
  bool query_per_scalar = true;    // true: K*D queries (reference); false: K queries (ACT)
  int64_t mlp_hidden = 1024;
  int64_t mlp_blocks = 2;
  int64_t state_dim = 0;           // > 0: the normalised state is a context token (state_proj); 0: none
  bool text = false;               // the pooled instruction is added to every query (text_proj)
  int64_t num_queries() const { return query_per_scalar ? chunk * action_dim : chunk; }
  int64_t num_parameters() const;
};

class ActionHead : public Module {
 public:
  ActionHead(const ActionHeadConfig& cfg, Rng& rng);
  // hidden (B, T, d_model); prefix_len: B values in [1, T]; state (B, state_dim) F32, given exactly when
  // state_dim > 0; text (B, d_model) F32, given exactly when cfg.text. drop_rng drives dropout in training mode.
  Tensor forward(const Tensor& hidden, const std::vector<int64_t>& prefix_len, Rng& drop_rng,
                 const Tensor& state = Tensor(), const Tensor& text = Tensor()) const;  // (B, K, D)
  // The (B, S, S) key-padding mask used above (S = max prefix + extra + Q): 1 where the key is a real context
  // token, the state token or a query (`extra` tokens after the padded context, always valid).
  static Tensor padding_mask(const std::vector<int64_t>& prefix_len, int64_t pmax, int64_t queries, int64_t extra = 0);
  const ActionHeadConfig& config() const { return cfg_; }

 private:
  ActionHeadConfig cfg_;

 public:
  Linear in_proj;
  std::unique_ptr<Linear> state_proj;  // state_dim -> d_head, when state_dim > 0
  std::unique_ptr<Linear> text_proj;   // d_model -> d_head, when text
  Tensor queries;  // (Q, d_head)
  std::vector<std::unique_ptr<EncoderLayer>> layers;
  MlpResNet out;
};

}  // namespace rynn::nn
