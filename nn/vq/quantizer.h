#pragma once
// Vector quantiser: nearest code for every spatial vector of z (N, C, h, w), codebook "embedding.weight" (Kc, C).
//   loss = ||sg(z) - e||^2 (codebook term; dropped with EMA) + beta ||z - sg(e)||^2 (commitment)
//   output = z + sg(e - z) (straight-through: forward e, gradient to z)
// Options: l2_codes (z and codes l2-normalised, nearest by cosine), EMA codebook updates (decay, Laplace
// smoothing) and dead-code restart (a code unused for `dead_after` training steps takes a random z of the batch).
// EMA and restarts change the codebook in place, only in training mode.
#include "core/rng.h"
#include "nn/embedding.h"
#include "nn/vq/vqgan_config.h"

namespace rynn::nn::vq {

struct QuantizerOutput {
  Tensor z_q;      // (N, C, h, w), straight-through
  Tensor indices;  // I64 (N, h, w)
  Tensor loss;     // scalar: codebook + beta * commitment (beta * commitment with EMA)
  int64_t codes_used = 0;  // distinct codes in this batch
  double perplexity = 0;   // exp(entropy of the code histogram)
  int64_t restarted = 0;   // codes restarted by this call
};

class VectorQuantizer : public Module {
 public:
  VectorQuantizer(const VqGanConfig& cfg, Rng& rng);
  QuantizerOutput forward(const Tensor& z, Rng& rng);
  Tensor lookup(const Tensor& indices) const;  // I64 (N, h, w) -> (N, C, h, w) (normalised codes with l2_codes)
  Embedding embedding;

 private:
  Tensor codes() const;  // (Kc, C), l2-normalised with l2_codes (differentiable)
  void ema_update(const Tensor& zf, const std::vector<int64_t>& idx);
  void restart_dead(const Tensor& zf, const std::vector<int64_t>& idx, Rng& rng, int64_t* restarted);
  VqGanConfig cfg_;
  std::vector<double> cluster_size_, embed_sum_;  // EMA state (Kc), (Kc, C)
  std::vector<int64_t> idle_steps_;               // training steps since each code was last used
};

}  // namespace rynn::nn::vq
