// Validation of the proxies (issue 8, REFERENCE.md 5): on structured synthetic sets, the Frechet distance
// between two halves of a real set is near zero next to corrupted sets, and lpips_proxy / fvd_proxy grow
// monotonically with blur strength, noise level and (fvd) the number of shuffled frames.
#include <gtest/gtest.h>

#include <cstdio>

#include "eval/fvd_proxy.h"
#include "eval/lpips_proxy.h"
#include "tests/eval/synthetic.h"

namespace rynn::eval {
namespace {

using testing::add_noise;
using testing::blur;
using testing::random_scene;
using testing::render_clip;
using testing::shuffle_frames;

constexpr int kH = 32, kW = 32, kT = 8, kHalf = 48;

// Clip features of a set after applying `corrupt` to every clip.
template <class F>
Eigen::MatrixXd set_features(const std::vector<Clip>& clips, F corrupt) {
  Eigen::MatrixXd m(clips.size(), kClipFeatureDim);
  for (size_t i = 0; i < clips.size(); ++i) m.row(i) = clip_features(corrupt(clips[i], i), "clip").transpose();
  return m;
}

struct RealSet {
  std::vector<Clip> a, b;  // two halves of one real set
  Eigen::MatrixXd fa, fb;
};

const RealSet& real_set() {
  static const RealSet s = [] {
    RealSet r;
    Rng rng(8);
    for (int i = 0; i < 2 * kHalf; ++i)
      (i < kHalf ? r.a : r.b).push_back(render_clip(random_scene(rng, kH, kW), kH, kW, kT));
    auto id = [](const Clip& c, size_t) { return c; };
    r.fa = set_features(r.a, id);
    r.fb = set_features(r.b, id);
    return r;
  }();
  return s;
}

Clip map_frames(const Clip& c, const std::function<Image(const Image&)>& f) {
  Clip out;
  for (const Image& im : c) out.push_back(f(im));
  return out;
}

std::vector<double> fvd_curve(const std::vector<double>& levels,
                              const std::function<Clip(const Clip&, size_t, double)>& corrupt) {
  const RealSet& r = real_set();
  std::vector<double> out;
  for (double lv : levels)
    out.push_back(fvd_proxy(r.fa, set_features(r.b, [&](const Clip& c, size_t i) { return corrupt(c, i, lv); })));
  return out;
}

void expect_increasing(const std::vector<double>& v, const char* what) {
  for (size_t i = 1; i < v.size(); ++i) EXPECT_GT(v[i], v[i - 1]) << what << " level " << i;
}

void print(const char* what, const std::vector<double>& v) {
  std::printf("%-24s", what);
  for (double x : v) std::printf(" %10.5f", x);
  std::printf("\n");
}

TEST(FvdProxy, HalvesOfARealSetAreCloseAndCorruptionsAreFar) {
  const RealSet& r = real_set();
  const double split = fvd_proxy(r.fa, r.fb);
  const double self = fvd_proxy(r.fa, r.fa);
  std::printf("fvd split %.5f self %.3g\n", split, self);
  EXPECT_NEAR(self, 0.0, 1e-9);

  const auto blur_fd = fvd_curve({0, 0.5, 1, 2, 3}, [](const Clip& c, size_t, double s) {
    return map_frames(c, [&](const Image& im) { return blur(im, s); });
  });
  const auto noise_fd = fvd_curve({0, 0.02, 0.05, 0.1, 0.2}, [](const Clip& c, size_t i, double s) {
    Rng rng(1000 + i);
    return map_frames(c, [&](const Image& im) { return add_noise(im, s, rng); });
  });
  const auto shuffle_fd = fvd_curve({0, 2, 4, 8}, [](const Clip& c, size_t i, double k) {
    Rng rng(2000 + i);
    return shuffle_frames(c, int(k), rng);
  });
  print("fvd blur 0 .5 1 2 3", blur_fd);
  print("fvd noise 0 .02 .05 .1 .2", noise_fd);
  print("fvd shuffle 0 2 4 8", shuffle_fd);
  EXPECT_DOUBLE_EQ(blur_fd[0], split);
  // "Near zero relative to corrupted sets": measured split 1.0 vs 14.3 (blur 2), 13.8 (noise .05),
  // 7.6 (all 8 frames shuffled) with kHalf = 48.
  EXPECT_LT(3 * split, blur_fd[3]);
  EXPECT_LT(3 * split, noise_fd[2]);
  EXPECT_LT(3 * split, shuffle_fd[3]);
  expect_increasing(blur_fd, "blur");
  expect_increasing(noise_fd, "noise");
  expect_increasing(shuffle_fd, "shuffle");
}

// Frame order only reaches the motion half of the clip feature: the appearance half (frame averages) is
// the same for a shuffled clip, the motion half grows.
TEST(FvdProxy, ShufflingChangesOnlyTheMotionFeatures) {
  const RealSet& r = real_set();
  constexpr int kMotionAt = 36;
  for (size_t i = 0; i < 8; ++i) {
    Rng rng(i);
    const Eigen::VectorXd a = clip_features(r.a[i], "clip"), b = clip_features(shuffle_frames(r.a[i], kT, rng), "s");
    EXPECT_LT((a.head(kMotionAt) - b.head(kMotionAt)).cwiseAbs().maxCoeff(), 1e-6) << "clip " << i;
    EXPECT_GT(b.tail(kClipFeatureDim - kMotionAt).sum(), a.tail(kClipFeatureDim - kMotionAt).sum()) << "clip " << i;
  }
}

TEST(LpipsProxy, GrowsWithBlurAndNoise) {
  const RealSet& r = real_set();
  const std::vector<double> blur_levels = {0.5, 1, 2, 3}, noise_levels = {0.02, 0.05, 0.1, 0.2};
  std::vector<double> mb(blur_levels.size()), mn(noise_levels.size());
  int n = 0;
  for (const Clip& c : r.a) {
    const Image& im = c[0];
    ++n;
    std::vector<double> b, z;
    for (double s : blur_levels) b.push_back(lpips_proxy(im, blur(im, s)));
    Rng rng(n);
    for (double s : noise_levels) z.push_back(lpips_proxy(im, add_noise(im, s, rng)));
    for (size_t i = 0; i < b.size(); ++i) mb[i] += b[i] / kHalf;
    for (size_t i = 0; i < z.size(); ++i) mn[i] += z[i] / kHalf;
    expect_increasing(b, "lpips blur (one image)");
    expect_increasing(z, "lpips noise (one image)");
  }
  print("lpips blur .5 1 2 3", mb);
  print("lpips noise .02 .05 .1 .2", mn);
  expect_increasing(mb, "lpips blur (mean)");
  expect_increasing(mn, "lpips noise (mean)");
}

}  // namespace
}  // namespace rynn::eval
