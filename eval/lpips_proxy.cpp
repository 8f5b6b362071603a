#include "eval/lpips_proxy.h"

#include <cmath>

#include "core/check.h"

namespace rynn::eval {

double lpips_distance(const std::vector<FeatureMap>& a, const std::vector<FeatureMap>& b) {
  RYNN_CHECK(a.size() == b.size()) << "lpips_distance: " << a.size() << " vs " << b.size() << " layers";
  constexpr double kEps = 1e-10;  // as LPIPS's normalize_tensor
  double total = 0;
  for (size_t l = 0; l < a.size(); ++l) {
    const FeatureMap &fa = a[l], &fb = b[l];
    RYNN_CHECK(fa.c == fb.c && fa.h == fb.h && fa.w == fb.w)
        << "lpips_distance: layer " << l << ": " << fa.c << "x" << fa.h << "x" << fa.w << " vs " << fb.c << "x"
        << fb.h << "x" << fb.w;
    const size_t plane = size_t(fa.h) * fa.w;
    double layer_sum = 0;
    for (size_t p = 0; p < plane; ++p) {
      double na = 0, nb = 0;
      for (int c = 0; c < fa.c; ++c) {
        na += double(fa.v[c * plane + p]) * fa.v[c * plane + p];
        nb += double(fb.v[c * plane + p]) * fb.v[c * plane + p];
      }
      const double ia = 1.0 / (std::sqrt(na) + kEps), ib = 1.0 / (std::sqrt(nb) + kEps);
      double d = 0;
      for (int c = 0; c < fa.c; ++c) {
        const double e = fa.v[c * plane + p] * ia - fb.v[c * plane + p] * ib;
        d += e * e;  // w_c = 1
      }
      layer_sum += d;
    }
    total += plane ? layer_sum / double(plane) : 0.0;
  }
  return total;
}

double lpips_proxy(const Image& a, const Image& b) {
  RYNN_CHECK(a.h == b.h && a.w == b.w && a.c == b.c) << "lpips_proxy: " << a.size_str() << " vs " << b.size_str();
  return lpips_distance(image_features(a), image_features(b));
}

}  // namespace rynn::eval
