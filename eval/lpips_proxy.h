#pragma once
// lpips_proxy: the LPIPS formula (Zhang et al. 2018) over the fixed features of eval/features.h:
//   d(a, b) = sum over layers l of  mean over positions (y, x) of  sum over channels c of
//             w_c * (n_a[c, y, x] - n_b[c, y, x])^2,    n = f / (||f over channels|| + 1e-10)
// with UNIFORM channel weights w_c = 1 (no learned calibration exists here; this is LPIPS's
// "lpips=False" baseline form). Each layer contributes at most 4, so d lies in [0, 4 * layers].
// Not comparable with published LPIPS.
#include <vector>

#include "eval/features.h"
#include "eval/image.h"

namespace rynn::eval {

// Layer lists must have matching shapes (RYNN_CHECK).
double lpips_distance(const std::vector<FeatureMap>& a, const std::vector<FeatureMap>& b);

// Same-shape images (RYNN_CHECK; callers check user input with check_same_size).
double lpips_proxy(const Image& a, const Image& b);

}  // namespace rynn::eval
