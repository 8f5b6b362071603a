#pragma once
// World-model video metrics over paired clips (ground truth vs generated): PSNR, SSIM and lpips_proxy per
// frame averaged over all frames of all pairs, and fvd_proxy between the two sets of clips.
// Used by `rynn metrics videos` and by the world-model evaluation.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "eval/image.h"

namespace rynn::eval {

struct VideoMetrics {
  double psnr = 0, ssim = 0, lpips_proxy = 0, fvd_proxy = 0;
  int64_t n = 0;       // clip pairs
  int64_t frames = 0;  // frame pairs
};

// Streams clip pairs in; keeps only running sums and the clip features.
class VideoMetricsAccumulator {
 public:
  // Frame counts and sizes must match: a rynn::Error naming both otherwise.
  void add(const Clip& real, const std::string& real_name, const Clip& fake, const std::string& fake_name);
  // fvd_proxy needs at least 2 pairs (rynn::Error otherwise).
  VideoMetrics result() const;

 private:
  double psnr_ = 0, ssim_ = 0, lpips_ = 0;
  int64_t frames_ = 0;
  std::vector<Eigen::VectorXd> real_feats_, fake_feats_;
};

// Pairs the videos of two directories by name (eval/video_io.h); a video without a partner is an error.
VideoMetrics compare_video_dirs(const std::string& real_dir, const std::string& fake_dir);

}  // namespace rynn::eval
