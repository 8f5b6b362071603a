#include "eval/features.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace rynn::eval {

namespace {

// (3, H, W) opponent channels.
FeatureMap opponent(const Image& img) {
  RYNN_CHECK(img.c == 1 || img.c == 3) << "image_features: need 1 or 3 channels, got " << img.size_str();
  FeatureMap o(kColourChannels, img.h, img.w);
  for (int y = 0; y < img.h; ++y)
    for (int x = 0; x < img.w; ++x) {
      if (img.c == 1) {
        o.at(0, y, x) = img.at(y, x, 0);
        continue;
      }
      const float r = img.at(y, x, 0), g = img.at(y, x, 1), b = img.at(y, x, 2);
      o.at(0, y, x) = (r + g + b) / 3.f;
      o.at(1, y, x) = r - g;
      o.at(2, y, x) = 0.5f * (r + g) - b;
    }
  return o;
}

FeatureMap avg_pool2(const FeatureMap& in) {
  FeatureMap o(in.c, in.h / 2, in.w / 2);
  for (int ch = 0; ch < in.c; ++ch)
    for (int y = 0; y < o.h; ++y)
      for (int x = 0; x < o.w; ++x)
        o.at(ch, y, x) = 0.25f * (in.at(ch, 2 * y, 2 * x) + in.at(ch, 2 * y, 2 * x + 1) +
                                  in.at(ch, 2 * y + 1, 2 * x) + in.at(ch, 2 * y + 1, 2 * x + 1));
  return o;
}

// 2*orientations kernels of (2r+1)^2 taps: even ones first, then odd ones.
std::vector<std::vector<float>> gabor_bank(const FeatureOptions& o) {
  const int r = o.gabor_radius, k = 2 * r + 1;
  const double pi = 3.14159265358979323846;
  std::vector<std::vector<float>> bank;
  for (int phase = 0; phase < 2; ++phase)
    for (int t = 0; t < o.orientations; ++t) {
      const double th = pi * t / o.orientations;
      std::vector<double> env(k * k), ker(k * k);
      double sum_env = 0, sum_ker = 0;
      for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
          const double g = std::exp(-(x * x + y * y) / (2 * o.gabor_sigma * o.gabor_sigma));
          const double u = 2 * pi * (x * std::cos(th) + y * std::sin(th)) / o.gabor_wavelength;
          const int i = (y + r) * k + (x + r);
          env[i] = g;
          ker[i] = g * (phase == 0 ? std::cos(u) : std::sin(u));
          sum_env += g;
          sum_ker += ker[i];
        }
      double l1 = 0;
      for (int i = 0; i < k * k; ++i) {
        ker[i] -= env[i] * sum_ker / sum_env;  // remove the DC response (even kernels)
        l1 += std::abs(ker[i]);
      }
      std::vector<float> kf(k * k);
      for (int i = 0; i < k * k; ++i) kf[i] = float(ker[i] / l1);
      bank.push_back(std::move(kf));
    }
  return bank;
}

// Layer = [colour (3), even Gabor (n), odd Gabor (n)] of `opp` (3, H, W).
FeatureMap layer(const FeatureMap& opp, const std::vector<std::vector<float>>& bank, int r) {
  const int H = opp.h, W = opp.w, K = 2 * r + 1;
  FeatureMap f(kColourChannels + int(bank.size()), H, W);
  std::copy(opp.v.begin(), opp.v.end(), f.v.begin());
  // Replicate-padded luminance, (H+2r, W+2r).
  const int Wp = W + 2 * r;
  std::vector<float> pad(size_t(H + 2 * r) * Wp);
  for (int y = 0; y < H + 2 * r; ++y)
    for (int x = 0; x < Wp; ++x)
      pad[size_t(y) * Wp + x] = opp.at(0, std::clamp(y - r, 0, H - 1), std::clamp(x - r, 0, W - 1));
  for (size_t b = 0; b < bank.size(); ++b) {
    const float* ker = bank[b].data();
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        float s = 0;
        for (int dy = 0; dy < K; ++dy) {
          const float* row = &pad[size_t(y + dy) * Wp + x];
          const float* kr = ker + dy * K;
          for (int dx = 0; dx < K; ++dx) s += kr[dx] * row[dx];
        }
        f.at(kColourChannels + int(b), y, x) = s;
      }
  }
  return f;
}

}  // namespace

std::vector<FeatureMap> image_features(const Image& img, const FeatureOptions& o) {
  static const FeatureOptions kDefault;
  static const auto kDefaultBank = gabor_bank(kDefault);
  const bool is_default = o.orientations == kDefault.orientations && o.gabor_sigma == kDefault.gabor_sigma &&
                          o.gabor_wavelength == kDefault.gabor_wavelength && o.gabor_radius == kDefault.gabor_radius;
  const auto bank = is_default ? kDefaultBank : gabor_bank(o);
  std::vector<FeatureMap> layers;
  FeatureMap opp = opponent(img);
  for (int s = 0; s < o.scales; ++s) {
    if (s > 0) {
      if (opp.h < 2 || opp.w < 2) break;
      opp = avg_pool2(opp);
    }
    layers.push_back(layer(opp, bank, o.gabor_radius));
  }
  return layers;
}

}  // namespace rynn::eval
