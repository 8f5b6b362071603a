#include "eval/psnr.h"

#include <cmath>

#include "core/check.h"

namespace rynn::eval {

double mean_squared_error(const Image& a, const Image& b) {
  RYNN_CHECK(a.h == b.h && a.w == b.w && a.c == b.c) << "mse: " << a.size_str() << " vs " << b.size_str();
  RYNN_CHECK(!a.px.empty()) << "mse: empty image";
  double s = 0;
  for (size_t i = 0; i < a.px.size(); ++i) {
    double d = double(a.px[i]) - double(b.px[i]);
    s += d * d;
  }
  return s / double(a.px.size());
}

double psnr(const Image& a, const Image& b, double data_range) {
  double m = mean_squared_error(a, b);
  if (m <= 0) return kPsnrCap;
  return std::min(kPsnrCap, 10.0 * std::log10(data_range * data_range / m));
}

}  // namespace rynn::eval
