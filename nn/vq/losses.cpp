#include "nn/vq/losses.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/check.h"
#include "core/ops/conv.h"
#include "core/ops/elementwise.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"
#include "core/ops/unary.h"

namespace rynn::nn::vq {

PerceptualLoss::PerceptualLoss(uint64_t seed, int64_t in) {
  Rng rng(seed);
  const int64_t widths[3] = {16, 32, 64};
  int64_t c = in;
  for (int i = 0; i < 3; ++i) {
    float std = std::sqrt(2.0f / (c * 9));  // He init keeps feature scales comparable across depths
    w_.push_back(Tensor::randn({widths[i], c, 3, 3}, rng, std));
    b_.push_back(Tensor::zeros({widths[i]}));
    stride_.push_back(i == 0 ? 1 : 2);
    c = widths[i];
  }
}

std::vector<Tensor> PerceptualLoss::features(const Tensor& x) const {
  std::vector<Tensor> f;
  Tensor h = x;
  for (size_t i = 0; i < w_.size(); ++i) {
    h = relu(conv2d(h, w_[i], b_[i], Conv2dOptions::same(1, stride_[i])));
    f.push_back(div(h, sqrt(add_scalar(sum(mul(h, h), {1}, true), 1e-10f))));
  }
  return f;
}

Tensor PerceptualLoss::operator()(const Tensor& x, const Tensor& y) const {
  auto fx = features(x), fy = features(y);
  Tensor loss = Tensor::scalar(0.0f);
  for (size_t i = 0; i < fx.size(); ++i) {
    Tensor d = sub(fx[i], fy[i]);
    loss = add(loss, mean(mul(d, d)));
  }
  return loss;
}

PatchDiscriminator::PatchDiscriminator(int64_t in, int64_t width, int64_t layers, Rng& rng) {
  int64_t c = in;
  for (int64_t i = 0; i <= layers; ++i) {
    bool last = i == layers;
    int64_t out = last ? 1 : width << std::min<int64_t>(i, 3);
    convs.push_back(std::make_unique<Conv2d>(c, out, 4, rng, Conv2dOptions::same(1, last ? 1 : 2)));
    register_module("convs." + std::to_string(i), *convs.back());
    if (i > 0 && !last) {
      norms.push_back(std::make_unique<GroupNorm>(32, out, 1e-5f));
      register_module("norms." + std::to_string(i - 1), *norms.back());
    }
    c = out;
  }
}

Tensor PatchDiscriminator::forward(const Tensor& x) const {
  Tensor h = x;
  for (size_t i = 0; i < convs.size(); ++i) {
    h = convs[i]->forward(h);
    if (i + 1 == convs.size()) break;
    if (i > 0) h = norms[i - 1]->forward(h);
    h = leaky_relu(h);
  }
  return h;
}

Tensor detail_weights(const Tensor& x, float strength) {
  RYNN_CHECK(x.dim() == 4 && x.dtype() == DType::F32)
      << "detail_weights: x " << to_string(x.shape()) << " must be f32 (N, C, H, W)";
  Tensor c = contiguous(x.detach());
  const int64_t N = c.size(0), C = c.size(1), H = c.size(2), W = c.size(3);
  Tensor w = Tensor::empty({N, 1, H, W});
  const float* px = c.data();
  float* pw = w.data();
  for (int64_t n = 0; n < N; ++n) {
    std::vector<double> d((size_t)(H * W), 0.0);
    for (int64_t ch = 0; ch < C; ++ch) {
      const float* img = px + (n * C + ch) * H * W;
      for (int64_t y = 0; y < H; ++y)
        for (int64_t xx = 0; xx < W; ++xx) {
          double s = 0;
          for (int64_t dy = -2; dy <= 2; ++dy)
            for (int64_t dx = -2; dx <= 2; ++dx) {
              int64_t yy = std::clamp<int64_t>(y + dy, 0, H - 1), xc = std::clamp<int64_t>(xx + dx, 0, W - 1);
              s += img[yy * W + xc];
            }
          d[(size_t)(y * W + xx)] += std::fabs(img[y * W + xx] - s / 25.0) / (double)C;
        }
    }
    double m = 0;
    for (double v : d) m += v;
    m /= (double)d.size();
    for (size_t i = 0; i < d.size(); ++i)
      pw[n * H * W + (int64_t)i] = (float)(1.0 + strength * (m > 0 ? d[i] / m : 0.0));
  }
  return w;
}

Tensor weighted_l1(const Tensor& pred, const Tensor& target, const Tensor& w) {
  RYNN_CHECK(pred.dim() == 4 && pred.shape() == target.shape() && w.dim() == 4 && w.size(0) == pred.size(0) &&
             w.size(1) == 1 && w.size(2) == pred.size(2) && w.size(3) == pred.size(3))
      << "weighted_l1: pred " << to_string(pred.shape()) << ", target " << to_string(target.shape()) << ", w "
      << to_string(w.shape()) << " (w must be (N, 1, H, W) of pred's N, H, W)";
  Tensor wd = w.detach();
  const float norm = 1.0f / ((float)pred.size(1) * sum(wd).item());
  return scale(sum(mul(abs(sub(pred, target)), wd)), norm);
}

Tensor leaky_relu(const Tensor& x, float slope) { return sub(relu(x), scale(relu(neg(x)), slope)); }

Tensor hinge_d_loss(const Tensor& real, const Tensor& fake) {
  return add(mean(relu(add_scalar(neg(real), 1.0f))), mean(relu(add_scalar(fake, 1.0f))));
}

Tensor hinge_g_loss(const Tensor& fake) { return neg(mean(fake)); }

}  // namespace rynn::nn::vq
