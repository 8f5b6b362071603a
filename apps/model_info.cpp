// needs: nn train
// rynn model info CONFIG: parameter counts, tokens per sample and training memory of a model config,
// computed from the dimensions alone (the model is never allocated). Schema: docs/model.md.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "apps/command.h"
#include "apps/model_yaml.h"
#include "core/check.h"
#include "nn/action_head.h"
#include "nn/decoder_config.h"
#include "nn/vq/vqgan_config.h"

namespace {

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("model info", argv, {});
  const auto& pos = args.positional();
  if (pos.empty()) rynn::throw_error("rynn model info: needs a CONFIG file (then optional key.sub=value overrides)");
  const rynn::app::ModelSpec m = rynn::app::read_model_spec(pos[0], {pos.begin() + 1, pos.end()});
  const auto& d = m.d;
  const auto& h = m.h;
  const auto& v = m.v;
  const int64_t vla = m.vla, wm = m.wm, T = m.T, B = m.B, image = m.image;
  const bool use_head = m.use_head;
  const int64_t p_dec = d.num_parameters(), p_head = use_head ? h.num_parameters() : 0, p_vq = v.num_parameters();
  const int64_t P = p_dec + p_head;
  const int64_t pb = m.pb, ab = m.ab;
  // Activations kept for backward, per token and layer (rynn's decoder): x, 2 RMSNorm outputs, q/k/v, the QK-norm
  // and RoPE outputs, attention output and its re-layout, residual (12 d), the SwiGLU gate/up/silu/product
  // (4 ffn), the attention log-sum-exp (heads). Plus embedding, final norm (2 d) and logits + their gradient (2 V).
  const int64_t hd = d.heads * d.hd();
  const int64_t per_tok = d.layers * (5 * d.d_model + 7 * hd + 4 * d.ffn + d.heads) + 2 * d.d_model + 2 * d.vocab;
  const int64_t act = B * T * per_tok * ab;
  const int64_t embed = d.vocab * d.d_model;

  nlohmann::json j;
  j["params_total"] = P;
  j["vocab"] = d.vocab;
  j["vocab_source"] = m.vocab_source;
  j["params"] = {{"decoder", p_dec},
                 {"decoder_embed_tokens", embed},
                 {"decoder_lm_head", embed},
                 {"decoder_layers", p_dec - 2 * embed - d.d_model},
                 {"decoder_per_layer", (p_dec - 2 * embed - d.d_model) / d.layers},
                 {"action_head", p_head},
                 {"vq_gan_frozen", p_vq}};
  j["tokens_per_vla_sample"] = vla;
  j["tokens_per_wm_sample"] = wm;
  j["tokens_per_image"] = image;
  j["head_context"] = m.head_context;  // the act_start head reads one more token, no more weights
  j["seq_len"] = T;
  j["batch"] = B;
  j["train_memory_bytes"] = {{"weights", P * pb},
                             {"gradients", P * pb},
                             {"adamw_state", P * 8},
                             {"activations", act},
                             {"total", P * pb * 2 + P * 8 + act}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("model info", "parameters, tokens per sample and training memory of a config (no allocation)",
             "usage: rynn model info CONFIG [key.sub=value ...]\n\n"
             "Reads model:, sequence:, vq:, data.image_size and train.batch of CONFIG (docs/model.md) and prints\n"
             "{params_total, vocab, vocab_source, params{...}, tokens_per_vla_sample, tokens_per_wm_sample,\n"
             "train_memory_bytes{weights, gradients, adamw_state, activations, total}}. The vocabulary is model.vocab\n"
             "when given, else the run's own (tokenizer/vocab.json beside a run's config.yaml), else the largest the\n"
             "run's tokenizers can make (sequence.text_vocab + 10 special + vq.codebook + 2 x 256 bins). Activations are those rynn's decoder keeps for backward\n"
             "at batch train.batch and the longer of the two sample kinds; the frozen VQ-GAN is not trained.",
             run);
