#pragma once
// Confidence intervals for success rates (binomial proportions).
namespace rynn::eval {

struct Interval {
  double lo = 0, hi = 0;
};

// Wilson score interval for k successes in n trials at the normal quantile z (1.96 = 95%):
//   centre = (p + z^2/(2n)) / (1 + z^2/n),  half = z sqrt(p(1-p)/n + z^2/(4n^2)) / (1 + z^2/n),  p = k/n.
// Unlike the normal (Wald) interval it stays inside [0, 1] and is not empty at k = 0 or k = n.
// n = 0 gives [0, 1] (nothing is known).
Interval wilson_interval(int k, int n, double z = 1.959963984540054);

}  // namespace rynn::eval
