// Losses, forward and backward side by side.
#include "core/ops/loss.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/row_math.h"
#include "core/ops/shape_ops.h"

namespace rynn {

namespace {
constexpr int64_t kParallelMin = 1 << 14;

// log(sum(exp(row))) of one contiguous row, max subtracted.
double row_logsumexp(const float* x, int64_t n) {
  float m = max_f32(x, n);
  thread_local std::vector<float> e;
  e.resize(n);
  exp_shift(x, m, 1.0f, e.data(), n);
  return (double)m + std::log(sum_f64(e.data(), n));
}
}  // namespace

// logits (N, C), targets I64 (N). Row i counts when targets[i] != ignore_index, with weight w_i = class_weights[t_i]
// (1 without weights):  loss = sum_i w_i (lse_i - x[i, t_i]) / sum_i w_i  +  z * sum_i lse_i^2 / count.
// d loss / d x[i, j] = w_i / W * (p_ij - [j == t_i]) + 2 z lse_i p_ij / count, with p = softmax(x[i]) recomputed
// from the saved lse in the backward (no (N, C) probabilities are kept).
Tensor cross_entropy(const Tensor& logits_in, const Tensor& targets_in, const CrossEntropyOptions& opt) {
  RYNN_CHECK(logits_in.dim() == 2 && logits_in.dtype() == DType::F32)
      << "cross_entropy: logits must be f32 (N, C), got " << to_string(logits_in.shape());
  RYNN_CHECK(targets_in.dtype() == DType::I64 && targets_in.dim() == 1 && targets_in.size(0) == logits_in.size(0))
      << "cross_entropy: targets must be i64 (N) for logits " << to_string(logits_in.shape()) << ", got "
      << dtype_name(targets_in.dtype()) << " " << to_string(targets_in.shape());
  const int64_t N = logits_in.size(0), C = logits_in.size(1);
  Tensor x = contiguous(logits_in.detach());
  Tensor t = contiguous(targets_in);
  Tensor w;
  if (opt.class_weights.defined()) {
    RYNN_CHECK(opt.class_weights.dim() == 1 && opt.class_weights.size(0) == C)
        << "cross_entropy: class_weights " << to_string(opt.class_weights.shape()) << " for " << C << " classes";
    w = contiguous(opt.class_weights.detach());
  }
  const float* xp = x.data();
  const int64_t* tp = t.data_i64();
  const float* wp = w.defined() ? w.data() : nullptr;
  for (int64_t i = 0; i < N; ++i)
    RYNN_CHECK(tp[i] == opt.ignore_index || (tp[i] >= 0 && tp[i] < C))
        << "cross_entropy: target " << tp[i] << " at row " << i << " out of range [0," << C << ")";

  // Per-row terms in parallel, summed in row order afterwards: an OpenMP reduction would add the threads'
  // partial sums in arrival order and make the loss (and a resumed run) differ in the last bits.
  std::vector<float> lse(N, 0.0f);
  std::vector<double> nll_row(N, 0.0), w_row(N, 0.0);
#pragma omp parallel for if (N * C > kParallelMin)
  for (int64_t i = 0; i < N; ++i) {
    if (tp[i] == opt.ignore_index) continue;
    double l = row_logsumexp(xp + i * C, C);
    lse[i] = (float)l;
    double wi = wp ? wp[tp[i]] : 1.0;
    nll_row[i] = wi * (l - xp[i * C + tp[i]]);
    w_row[i] = wi;
  }
  double nll_sum = 0, w_sum = 0, z_sum = 0;
  int64_t count = 0;
  for (int64_t i = 0; i < N; ++i) {
    if (tp[i] == opt.ignore_index) continue;
    nll_sum += nll_row[i];
    w_sum += w_row[i];
    z_sum += (double)lse[i] * lse[i];
    count += 1;
  }
  double loss = 0;
  if (count > 0) {
    if (w_sum != 0) loss += nll_sum / w_sum;
    loss += opt.z_loss * z_sum / count;
  }
  Tensor out = Tensor::scalar((float)loss);

  if (needs_grad({&logits_in})) {
    float z = opt.z_loss;
    int64_t ignore = opt.ignore_index;
    double inv_w = w_sum != 0 ? 1.0 / w_sum : 0.0;
    record(out, "cross_entropy", {logits_in}, [x, t, w, lse, N, C, z, ignore, inv_w, count](const Tensor& g) {
      float go = g.item();
      if (count == 0) return std::vector<Tensor>{Tensor::zeros({N, C})};
      Tensor gx = Tensor::empty({N, C});
      const float* xp = x.data();
      const int64_t* tp = t.data_i64();
      const float* wp = w.defined() ? w.data() : nullptr;
      float* op = gx.data();
#pragma omp parallel for if (N * C > kParallelMin)
      for (int64_t i = 0; i < N; ++i) {
        float* row = op + i * C;
        if (tp[i] == ignore) {
          std::fill(row, row + C, 0.0f);
          continue;
        }
        float wi = (float)((wp ? wp[tp[i]] : 1.0) * inv_w) * go;
        float zi = (float)(2.0 * z * lse[i] / count) * go;
        exp_shift(xp + i * C, (float)lse[i], wi + zi, row, C);  // p * (w/W + 2 z lse / count)
        row[tp[i]] -= wi;
      }
      return std::vector<Tensor>{gx};
    });
  }
  return out;
}

namespace {
// Shared by l1_loss and mse_loss: loss = mean(f(pred - target)); d/dpred = df(diff) / n, d/dtarget = -that.
template <class F, class DF>
Tensor pointwise_loss(const Tensor& pred, const Tensor& target, const char* name, F f, DF df) {
  RYNN_CHECK(pred.shape() == target.shape() && pred.dtype() == DType::F32 && target.dtype() == DType::F32)
      << name << ": pred " << to_string(pred.shape()) << " and target " << to_string(target.shape())
      << " must be f32 of one shape";
  RYNN_CHECK(pred.numel() > 0) << name << ": empty input";
  Tensor p = contiguous(pred.detach()), q = contiguous(target.detach());
  const float *pp = p.data(), *qp = q.data();
  int64_t n = p.numel();
  double acc = 0;
  for (int64_t i = 0; i < n; ++i) acc += f(pp[i] - qp[i]);  // serial: a fixed summation order
  Tensor out = Tensor::scalar((float)(acc / n));
  if (needs_grad({&pred, &target})) {
    bool gp = pred.requires_grad(), gt = target.requires_grad();
    record(out, name, {pred, target}, [p, q, n, gp, gt, df](const Tensor& g) {
      float s = g.item() / (float)n;
      Tensor d = Tensor::empty(p.shape());
      const float *pp = p.data(), *qp = q.data();
      float* dp = d.data();
#pragma omp parallel for if (n > kParallelMin)
      for (int64_t i = 0; i < n; ++i) dp[i] = df(pp[i] - qp[i]) * s;
      Tensor dt;
      if (gt) {
        dt = Tensor::empty(p.shape());
        for (int64_t i = 0; i < n; ++i) dt.data()[i] = -dp[i];
      }
      return std::vector<Tensor>{gp ? d : Tensor(), dt};
    });
  }
  return out;
}
}  // namespace

Tensor l1_loss(const Tensor& pred, const Tensor& target) {
  return pointwise_loss(
      pred, target, "l1_loss", [](float e) { return (double)std::fabs(e); },
      [](float e) { return e > 0 ? 1.0f : (e < 0 ? -1.0f : 0.0f); });
}

Tensor mse_loss(const Tensor& pred, const Tensor& target) {
  return pointwise_loss(
      pred, target, "mse_loss", [](float e) { return (double)e * e; }, [](float e) { return 2.0f * e; });
}

}  // namespace rynn
