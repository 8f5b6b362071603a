#include "eval/ssim.h"

#include <cmath>
#include <vector>

#include "core/check.h"

namespace rynn::eval {

int ssim_radius(const SsimOptions& o) { return int(o.truncate * o.sigma + 0.5); }

namespace {

// Normalised 1-D Gaussian taps, as scipy.ndimage._gaussian_kernel1d: exp(-x^2 / (2 sigma^2)) / sum.
std::vector<double> gaussian_taps(double sigma, int r) {
  std::vector<double> w(2 * r + 1);
  double s = 0;
  for (int i = -r; i <= r; ++i) s += (w[i + r] = std::exp(-0.5 * double(i) * i / (sigma * sigma)));
  for (double& v : w) v /= s;
  return w;
}

// Mean SSIM of one channel `ch`. Five moments (x, y, xx, yy, xy) are filtered separably: horizontal pass
// over all rows into (H, W-2r), vertical pass into (H-2r, W-2r).
double ssim_channel(const Image& a, const Image& b, int ch, const std::vector<double>& w, int r,
                    const SsimOptions& o) {
  const int H = a.h, W = a.w, Wv = W - 2 * r, Hv = H - 2 * r;
  const int K = 2 * r + 1;
  std::vector<double> hx(size_t(H) * Wv * 5);  // (H, Wv, 5)
  std::vector<double> xa(W), xb(W);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      xa[x] = a.at(y, x, ch);
      xb[x] = b.at(y, x, ch);
    }
    for (int x = 0; x < Wv; ++x) {
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = 0; k < K; ++k) {
        double p = xa[x + k], q = xb[x + k], wk = w[k];
        m[0] += wk * p;
        m[1] += wk * q;
        m[2] += wk * p * p;
        m[3] += wk * q * q;
        m[4] += wk * p * q;
      }
      double* dst = &hx[(size_t(y) * Wv + x) * 5];
      for (int i = 0; i < 5; ++i) dst[i] = m[i];
    }
  }
  const double c1 = (o.k1 * o.data_range) * (o.k1 * o.data_range);
  const double c2 = (o.k2 * o.data_range) * (o.k2 * o.data_range);
  double total = 0;
  for (int y = 0; y < Hv; ++y)
    for (int x = 0; x < Wv; ++x) {
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = 0; k < K; ++k) {
        const double* src = &hx[(size_t(y + k) * Wv + x) * 5];
        for (int i = 0; i < 5; ++i) m[i] += w[k] * src[i];
      }
      const double ux = m[0], uy = m[1];
      const double vx = m[2] - ux * ux, vy = m[3] - uy * uy, vxy = m[4] - ux * uy;
      const double num = (2 * ux * uy + c1) * (2 * vxy + c2);
      const double den = (ux * ux + uy * uy + c1) * (vx + vy + c2);
      total += num / den;
    }
  return total / (double(Hv) * Wv);
}

}  // namespace

double ssim(const Image& a, const Image& b, const SsimOptions& o) {
  RYNN_CHECK(a.h == b.h && a.w == b.w && a.c == b.c) << "ssim: " << a.size_str() << " vs " << b.size_str();
  const int r = ssim_radius(o);
  if (a.h < 2 * r + 1 || a.w < 2 * r + 1)
    throw_error("ssim: image ", a.size_str(), " is smaller than the ", 2 * r + 1, "x", 2 * r + 1, " window");
  const auto w = gaussian_taps(o.sigma, r);
  double s = 0;
  for (int ch = 0; ch < a.c; ++ch) s += ssim_channel(a, b, ch, w, r, o);
  return s / a.c;
}

}  // namespace rynn::eval
