#include "eval/confidence.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace rynn::eval {

Interval wilson_interval(int k, int n, double z) {
  RYNN_CHECK(k >= 0 && k <= n) << "wilson_interval: k = " << k << ", n = " << n;
  if (n == 0) return {0.0, 1.0};
  const double nn = n, p = k / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace rynn::eval
