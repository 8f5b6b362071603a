#include "eval/video_metrics.h"

#include "core/check.h"
#include "eval/features.h"
#include "eval/fvd_proxy.h"
#include "eval/frechet.h"
#include "eval/lpips_proxy.h"
#include "eval/psnr.h"
#include "eval/ssim.h"
#include "eval/video_io.h"

namespace rynn::eval {

void VideoMetricsAccumulator::add(const Clip& real, const std::string& real_name, const Clip& fake,
                                  const std::string& fake_name) {
  if (real.size() != fake.size())
    throw_error(fake_name, ": ", fake.size(), " frames but ", real_name, " has ", real.size());
  for (size_t t = 0; t < real.size(); ++t)
    check_same_size(real[t], real_name + " frame " + std::to_string(t), fake[t],
                    fake_name + " frame " + std::to_string(t));
  const int T = int(real.size());
  // Checked here: nothing may throw inside the parallel loop.
  const int win = 2 * ssim_radius() + 1;
  if (T > 0 && (real[0].h < win || real[0].w < win))
    throw_error(real_name, ": frames are ", real[0].size_str(), ", smaller than the ", win, "x", win, " SSIM window");
  if (T > 0 && real[0].c != 3 && real[0].c != 1) throw_error(real_name, ": frames need 1 or 3 channels");
  std::vector<std::vector<FeatureMap>> fr(T), ff(T);
  std::vector<double> p(T), s(T), l(T);
#pragma omp parallel for schedule(dynamic)
  for (int t = 0; t < T; ++t) {
    p[t] = psnr(real[t], fake[t]);
    s[t] = ssim(real[t], fake[t]);
    fr[t] = image_features(real[t]);
    ff[t] = image_features(fake[t]);
    l[t] = lpips_distance(fr[t], ff[t]);
  }
  for (int t = 0; t < T; ++t) {
    psnr_ += p[t];
    ssim_ += s[t];
    lpips_ += l[t];
  }
  frames_ += T;
  real_feats_.push_back(clip_features(fr, real_name));
  fake_feats_.push_back(clip_features(ff, fake_name));
}

VideoMetrics VideoMetricsAccumulator::result() const {
  VideoMetrics m;
  m.n = int64_t(real_feats_.size());
  m.frames = frames_;
  if (m.n < 2) throw_error("fvd_proxy: ", m.n, " video pair(s); a Frechet distance needs at least 2");
  m.psnr = psnr_ / frames_;
  m.ssim = ssim_ / frames_;
  m.lpips_proxy = lpips_ / frames_;
  Eigen::MatrixXd r(m.n, kClipFeatureDim), f(m.n, kClipFeatureDim);
  for (int64_t i = 0; i < m.n; ++i) {
    r.row(i) = real_feats_[i].transpose();
    f.row(i) = fake_feats_[i].transpose();
  }
  m.fvd_proxy = fvd_proxy(r, f);
  return m;
}

VideoMetrics compare_video_dirs(const std::string& real_dir, const std::string& fake_dir) {
  const auto real = list_videos(real_dir), fake = list_videos(fake_dir);
  for (const auto& [name, path] : real)
    if (!fake.count(name)) throw_error(fake_dir, ": no video named '", name, "' to pair with ", path);
  for (const auto& [name, path] : fake)
    if (!real.count(name)) throw_error(real_dir, ": no video named '", name, "' to pair with ", path);
  VideoMetricsAccumulator acc;
  for (const auto& [name, path] : real) acc.add(read_video(path), path, read_video(fake.at(name)), fake.at(name));
  return acc.result();
}

}  // namespace rynn::eval
