#pragma once
// PSNR for images in [0, 1] (REFERENCE.md 5): 10 log10(range^2 / MSE) over all pixels and channels,
// as skimage.metrics.peak_signal_noise_ratio(a, b, data_range=1).
#include "eval/image.h"

namespace rynn::eval {

// PSNR of identical images is infinite; metrics report it capped here so that averages and JSON stay finite.
inline constexpr double kPsnrCap = 100.0;

double mean_squared_error(const Image& a, const Image& b);  // mean over H*W*C, in double
double psnr(const Image& a, const Image& b, double data_range = 1.0);  // capped at kPsnrCap

}  // namespace rynn::eval
