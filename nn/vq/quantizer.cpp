#include "nn/vq/quantizer.h"

#include <cmath>
#include <limits>
#include <set>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/elementwise.h"
#include "core/ops/gradient_tricks.h"
#include "core/ops/loss.h"
#include "core/ops/matmul.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"

namespace rynn::nn::vq {

namespace {
Tensor l2n(const Tensor& x) { return div(x, sqrt(add_scalar(sum(mul(x, x), {-1}, true), 1e-12f))); }
}  // namespace

VectorQuantizer::VectorQuantizer(const VqGanConfig& c, Rng& rng) : embedding(c.codebook, c.code_dim, rng, 1.0f), cfg_(c) {
  // Codes start U(-1/Kc, 1/Kc) as taming's VQ layer.
  float b = 1.0f / c.codebook;
  Tensor u = Tensor::uniform({c.codebook, c.code_dim}, rng, -b, b);
  copy_to_contiguous(u, embedding.weight.data());
  register_module("embedding", embedding);
  if (c.ema) {
    // EMA state starts as if every code had been seen once at its initial value.
    cluster_size_.assign(c.codebook, 1.0);
    embed_sum_.assign(embedding.weight.data(), embedding.weight.data() + c.codebook * c.code_dim);
  }
  idle_steps_.assign(c.codebook, 0);
}

Tensor VectorQuantizer::codes() const { return cfg_.l2_codes ? l2n(embedding.weight) : embedding.weight; }

Tensor VectorQuantizer::lookup(const Tensor& indices) const {
  int64_t N = indices.size(0), h = indices.size(1), w = indices.size(2);
  Tensor e = index_select(codes(), 0, reshape(indices.contiguous(), {N * h * w}));  // (M, C)
  return permute(reshape(e, {N, h, w, cfg_.code_dim}), {0, 3, 1, 2}).contiguous();
}

QuantizerOutput VectorQuantizer::forward(const Tensor& z, Rng& rng) {
  RYNN_CHECK(z.dim() == 4 && z.size(1) == cfg_.code_dim) << "quantizer: z " << to_string(z.shape()) << ", code_dim "
                                                         << cfg_.code_dim;
  const int64_t N = z.size(0), C = z.size(1), h = z.size(2), w = z.size(3), M = N * h * w, Kc = cfg_.codebook;
  Tensor zf = reshape(permute(z, {0, 2, 3, 1}), {M, C});  // (M, C)
  if (cfg_.l2_codes) zf = l2n(zf);
  Tensor E = codes();
  // Nearest code: argmin ||z||^2 - 2 z.e + ||e||^2 (no gradient).
  std::vector<int64_t> idx(M);
  {
    NoGradGuard ng;
    Tensor zc = zf.detach().contiguous(), ec = E.detach().contiguous();
    Tensor dots = matmul(zc, transpose(ec, 0, 1)).contiguous();  // (M, Kc)
    std::vector<float> en(Kc);
    for (int64_t k = 0; k < Kc; ++k) {
      double s = 0;
      for (int64_t c = 0; c < C; ++c) s += (double)ec.data()[k * C + c] * ec.data()[k * C + c];
      en[k] = s;
    }
    for (int64_t m = 0; m < M; ++m) {
      const float* d = dots.data() + m * Kc;
      float best = std::numeric_limits<float>::infinity();
      for (int64_t k = 0; k < Kc; ++k) {
        float v = en[k] - 2.0f * d[k];
        if (v < best) {
          best = v;
          idx[m] = k;
        }
      }
    }
  }
  Tensor ti = Tensor::from_i64(idx, {M});
  Tensor zq = index_select(E, 0, ti);  // (M, C)
  QuantizerOutput out;
  Tensor commit = mse_loss(zf, stop_gradient(zq));
  out.loss = cfg_.ema ? scale(commit, cfg_.beta) : add(mse_loss(zq, stop_gradient(zf)), scale(commit, cfg_.beta));
  Tensor st = straight_through(zf, zq);
  out.z_q = permute(reshape(st, {N, h, w, C}), {0, 3, 1, 2}).contiguous();
  out.indices = Tensor::from_i64(idx, {N, h, w});

  std::vector<int64_t> hist(Kc, 0);
  for (auto k : idx) ++hist[k];
  double ent = 0;
  for (auto c : hist)
    if (c) {
      ++out.codes_used;
      double p = (double)c / M;
      ent -= p * std::log(p);
    }
  out.perplexity = std::exp(ent);
  if (training()) {
    NoGradGuard ng;
    Tensor zc = zf.detach().contiguous();
    if (cfg_.ema) ema_update(zc, idx);
    if (cfg_.restart_dead_codes) restart_dead(zc, idx, rng, &out.restarted);
  }
  return out;
}

void VectorQuantizer::ema_update(const Tensor& zf, const std::vector<int64_t>& idx) {
  const int64_t Kc = cfg_.codebook, C = cfg_.code_dim, M = idx.size();
  const double d = cfg_.ema_decay, eps = 1e-5;
  std::vector<double> cnt(Kc, 0.0), sums(Kc * C, 0.0);
  for (int64_t m = 0; m < M; ++m) {
    cnt[idx[m]] += 1;
    for (int64_t c = 0; c < C; ++c) sums[idx[m] * C + c] += zf.data()[m * C + c];
  }
  double n = 0;
  for (int64_t k = 0; k < Kc; ++k) {
    cluster_size_[k] = d * cluster_size_[k] + (1 - d) * cnt[k];
    n += cluster_size_[k];
    for (int64_t c = 0; c < C; ++c) embed_sum_[k * C + c] = d * embed_sum_[k * C + c] + (1 - d) * sums[k * C + c];
  }
  float* e = embedding.weight.data();
  for (int64_t k = 0; k < Kc; ++k) {
    double cs = (cluster_size_[k] + eps) / (n + Kc * eps) * n;  // Laplace smoothing
    for (int64_t c = 0; c < C; ++c) e[k * C + c] = (float)(embed_sum_[k * C + c] / cs);
  }
}

void VectorQuantizer::restart_dead(const Tensor& zf, const std::vector<int64_t>& idx, Rng& rng, int64_t* restarted) {
  const int64_t Kc = cfg_.codebook, C = cfg_.code_dim, M = idx.size();
  std::vector<char> used(Kc, 0);
  for (auto k : idx) used[k] = 1;
  float* e = embedding.weight.data();
  for (int64_t k = 0; k < Kc; ++k) {
    idle_steps_[k] = used[k] ? 0 : idle_steps_[k] + 1;
    if (idle_steps_[k] < cfg_.dead_after) continue;
    int64_t m = rng.randint(M);
    for (int64_t c = 0; c < C; ++c) e[k * C + c] = zf.data()[m * C + c];
    if (cfg_.ema) {
      cluster_size_[k] = 1.0;
      for (int64_t c = 0; c < C; ++c) embed_sum_[k * C + c] = zf.data()[m * C + c];
    }
    idle_steps_[k] = 0;
    ++*restarted;
  }
}

}  // namespace rynn::nn::vq
