#include "eval/fvd_proxy.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "eval/frechet.h"

namespace rynn::eval {

namespace {

constexpr int kScales = 3;
constexpr int kOrient = 4;
constexpr int kAppearancePerScale = 8;
constexpr int kLayoutDim = 12;
constexpr int kMotionPerScale = 7;
// Energies and differences enter as log(v + kLogEps): blur, noise and shuffling change them by factors,
// and in linear units they would be drowned by the between-scene variance of the colour means.
constexpr double kLogEps = 1e-3;
static_assert(kScales * kAppearancePerScale + kLayoutDim + kScales * kMotionPerScale == kClipFeatureDim,
              "update kClipFeatureDim and the layout comment in fvd_proxy.h together");

// Appends the 8 appearance statistics of one layer.
void appearance(const FeatureMap& f, double* out) {
  const size_t plane = size_t(f.h) * f.w;
  for (int c = 0; c < kColourChannels; ++c) {
    double s = 0;
    for (size_t p = 0; p < plane; ++p) s += f.v[c * plane + p];
    out[c] = s / plane;
  }
  double ss = 0;
  for (size_t p = 0; p < plane; ++p) {
    const double d = f.v[p] - out[0];
    ss += d * d;
  }
  out[3] = std::log(std::sqrt(ss / plane) + kLogEps);
  for (int o = 0; o < kOrient; ++o) {
    const float* e = &f.v[(kColourChannels + o) * plane];
    const float* q = &f.v[(kColourChannels + kOrient + o) * plane];
    double s = 0;
    for (size_t p = 0; p < plane; ++p) s += std::sqrt(double(e[p]) * e[p] + double(q[p]) * q[p]);
    out[4 + o] = std::log(s / plane + kLogEps);
  }
}

// Means of L, RG, BY in the 2x2 quadrants of the layer (12 values).
void layout(const FeatureMap& f, double* out) {
  const int ys[3] = {0, std::max(1, f.h / 2), f.h}, xs[3] = {0, std::max(1, f.w / 2), f.w};
  int k = 0;
  for (int qy = 0; qy < 2; ++qy)
    for (int qx = 0; qx < 2; ++qx) {
      const int y0 = std::min(ys[qy], f.h - 1), y1 = std::max(ys[qy + 1], y0 + 1);
      const int x0 = std::min(xs[qx], f.w - 1), x1 = std::max(xs[qx + 1], x0 + 1);
      for (int c = 0; c < kColourChannels; ++c) {
        double s = 0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) s += f.at(c, y, x);
        out[k++] = s / (double(y1 - y0) * (x1 - x0));
      }
    }
}

// The 7 motion statistics of the difference of two same-shape layers.
void motion(const FeatureMap& a, const FeatureMap& b, double* out) {
  const size_t plane = size_t(a.h) * a.w;
  for (int c = 0; c < kColourChannels; ++c) {
    double s = 0;
    for (size_t p = 0; p < plane; ++p) s += std::abs(double(b.v[c * plane + p]) - a.v[c * plane + p]);
    out[c] = std::log(s / plane + kLogEps);
  }
  for (int o = 0; o < kOrient; ++o) {
    const size_t ie = (kColourChannels + o) * plane, io = (kColourChannels + kOrient + o) * plane;
    double s = 0;
    for (size_t p = 0; p < plane; ++p) {
      const double de = double(b.v[ie + p]) - a.v[ie + p], dq = double(b.v[io + p]) - a.v[io + p];
      s += std::sqrt(de * de + dq * dq);
    }
    out[kColourChannels + o] = std::log(s / plane + kLogEps);
  }
}

}  // namespace

Eigen::VectorXd clip_features(const std::vector<std::vector<FeatureMap>>& frames, const std::string& what) {
  if (frames.size() < 2) throw_error(what, ": ", frames.size(), " frame(s); fvd_proxy needs clips of at least 2");
  for (const auto& f : frames) {
    if (f.size() != size_t(kScales)) throw_error(what, ": frames too small for fvd_proxy (need at least 4x4 pixels)");
    RYNN_CHECK(f[0].c == kColourChannels + 2 * kOrient) << "clip_features: expects the default feature layers";
    for (int s = 0; s < kScales; ++s)
      RYNN_CHECK(f[s].h == frames[0][s].h && f[s].w == frames[0][s].w) << "clip_features: frame sizes differ";
  }
  Eigen::VectorXd v = Eigen::VectorXd::Zero(kClipFeatureDim);
  const int motion_at = kScales * kAppearancePerScale + kLayoutDim;
  double tmp[kAppearancePerScale + kLayoutDim];
  for (const auto& f : frames) {
    for (int s = 0; s < kScales; ++s) {
      appearance(f[s], tmp);
      for (int i = 0; i < kAppearancePerScale; ++i) v[s * kAppearancePerScale + i] += tmp[i];
    }
    layout(f[kScales - 1], tmp);
    for (int i = 0; i < kLayoutDim; ++i) v[kScales * kAppearancePerScale + i] += tmp[i];
  }
  v.head(motion_at) /= double(frames.size());
  for (size_t t = 0; t + 1 < frames.size(); ++t)
    for (int s = 0; s < kScales; ++s) {
      motion(frames[t][s], frames[t + 1][s], tmp);
      for (int i = 0; i < kMotionPerScale; ++i) v[motion_at + s * kMotionPerScale + i] += tmp[i];
    }
  v.tail(kClipFeatureDim - motion_at) /= double(frames.size() - 1);
  return v;
}

Eigen::VectorXd clip_features(const Clip& clip, const std::string& what) {
  std::vector<std::vector<FeatureMap>> f;
  f.reserve(clip.size());
  for (const Image& img : clip) f.push_back(image_features(img));
  return clip_features(f, what);
}

double fvd_proxy(const Eigen::MatrixXd& real, const Eigen::MatrixXd& fake) {
  return frechet_distance(real, "real clips", fake, "fake clips");
}

double fvd_proxy(const std::vector<Clip>& real, const std::vector<Clip>& fake) {
  auto feats = [](const std::vector<Clip>& clips, const std::string& set) {
    Eigen::MatrixXd m(clips.size(), kClipFeatureDim);
    for (size_t i = 0; i < clips.size(); ++i)
      m.row(i) = clip_features(clips[i], set + " clip " + std::to_string(i)).transpose();
    return m;
  };
  return fvd_proxy(feats(real, "real"), feats(fake, "fake"));
}

}  // namespace rynn::eval
