// PSNR, SSIM, the fixed features, lpips_proxy and the clip features on inputs whose answers are known by
// hand, and the user-facing errors of the image and video readers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "core/check.h"
#include "eval/features.h"
#include "eval/frechet.h"
#include "eval/fvd_proxy.h"
#include "eval/lpips_proxy.h"
#include "eval/psnr.h"
#include "eval/ssim.h"
#include "eval/video_io.h"
#include "tests/eval/synthetic.h"

namespace rynn::eval {
namespace {

std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/eval/" + name; }

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

Image constant(int h, int w, float r, float g, float b) {
  Image img(h, w, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img.at(y, x, 0) = r;
      img.at(y, x, 1) = g;
      img.at(y, x, 2) = b;
    }
  return img;
}

TEST(Psnr, KnownValues) {
  const Image a = constant(8, 8, 0.5f, 0.5f, 0.5f), b = constant(8, 8, 0.6f, 0.6f, 0.6f);
  EXPECT_NEAR(mean_squared_error(a, b), 0.01, 1e-8);
  EXPECT_NEAR(psnr(a, b), 20.0, 1e-5);
  EXPECT_EQ(psnr(a, a), kPsnrCap);
  Image c = a;
  c.at(0, 0, 0) = 1.0f;  // one of 192 values off by 0.5
  EXPECT_NEAR(psnr(a, c), 10 * std::log10(192 / 0.25), 1e-5);
}

TEST(Ssim, IdentityConstantsAndOneWindow) {
  Rng rng(1);
  testing::Scene s = testing::random_scene(rng, 20, 24);
  const Image a = testing::render(s, 20, 24);
  EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
  // Constant images: variances vanish, SSIM = (2 ab + C1) / (a^2 + b^2 + C1) per channel.
  const double c1 = 1e-4;
  auto lum = [&](double p, double q) { return (2 * p * q + c1) / (p * p + q * q + c1); };
  const Image k1 = constant(12, 12, 0.2f, 0.5f, 0.9f), k2 = constant(12, 12, 0.3f, 0.5f, 0.4f);
  EXPECT_NEAR(ssim(k1, k2), (lum(0.2f, 0.3f) + lum(0.5f, 0.5f) + lum(0.9f, 0.4f)) / 3, 1e-6);
  // An 11x11 image holds exactly one valid window: SSIM is the Gaussian-weighted formula at its centre
  // with population (co)variances, written out here in 2-D.
  Image p(11, 11, 1), q(11, 11, 1);
  for (float& v : p.px) v = float(rng.uniform());
  for (size_t i = 0; i < q.px.size(); ++i) q.px[i] = std::clamp(float(p.px[i] + 0.3 * rng.normal()), 0.f, 1.f);
  double wsum = 0, mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) wsum += std::exp(-((y - 5) * (y - 5) + (x - 5) * (x - 5)) / (2 * 1.5 * 1.5));
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x) {
      const double w = std::exp(-((y - 5) * (y - 5) + (x - 5) * (x - 5)) / (2 * 1.5 * 1.5)) / wsum;
      const double u = p.at(y, x, 0), v = q.at(y, x, 0);
      mx += w * u;
      my += w * v;
      sxx += w * u * u;
      syy += w * v * v;
      sxy += w * u * v;
    }
  const double vx = sxx - mx * mx, vy = syy - my * my, cxy = sxy - mx * my, c2 = 9e-4;
  const double want = (2 * mx * my + c1) * (2 * cxy + c2) / ((mx * mx + my * my + c1) * (vx + vy + c2));
  EXPECT_NEAR(ssim(p, q), want, 1e-12);
  // Too small for the window: a user error, not a crash.
  EXPECT_NE(error_of([] { ssim(Image(10, 30, 3), Image(10, 30, 3)); }).find("smaller than the 11x11 window"),
            std::string::npos);
}

TEST(Features, LayersRespondAsDesigned) {
  // 32x32 RGB -> 3 layers of 11 channels at 32, 16, 8 px.
  const Image flat = constant(32, 32, 0.8f, 0.2f, 0.4f);
  const auto f = image_features(flat);
  ASSERT_EQ(f.size(), 3u);
  const int sizes[3] = {32, 16, 8};
  for (int l = 0; l < 3; ++l) {
    EXPECT_EQ(f[l].c, 11);
    EXPECT_EQ(f[l].h, sizes[l]);
    EXPECT_EQ(f[l].w, sizes[l]);
    // Colour-opponent channels; Gabor kernels are DC-free, so a flat image gives no edge response.
    EXPECT_NEAR(f[l].at(0, 3, 3), (0.8 + 0.2 + 0.4) / 3, 1e-6);
    EXPECT_NEAR(f[l].at(1, 3, 3), 0.8 - 0.2, 1e-6);
    EXPECT_NEAR(f[l].at(2, 3, 3), 0.5 - 0.4, 1e-6);
    for (int c = 3; c < 11; ++c) EXPECT_NEAR(f[l].at(c, 4, 4), 0.0, 1e-6) << "layer " << l << " ch " << c;
  }
  // Stripes varying along x at the Gabor wavelength (4 px): orientation 0 (channels 3 / 7) dominates,
  // orientation 90 (channels 5 / 9) sees nothing.
  Image stripes(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) stripes.at(y, x, c) = 0.5f + 0.5f * float(std::cos(2 * M_PI * x / 4.0));
  const auto g = image_features(stripes);
  auto energy = [&](int o) {
    double s = 0;
    for (int y = 8; y < 24; ++y)
      for (int x = 8; x < 24; ++x) s += std::hypot(g[0].at(3 + o, y, x), g[0].at(7 + o, y, x));
    return s / 256;
  };
  EXPECT_GT(energy(0), 0.2);
  EXPECT_GT(energy(0), 5 * energy(1));
  EXPECT_LT(energy(2), 1e-3);
  // L1-normalised kernels: |response| <= 0.5 for inputs in [0, 1].
  for (const auto& l : g)
    for (int c = 3; c < 11; ++c)
      for (int i = 0; i < l.h * l.w; ++i) EXPECT_LE(std::abs(l.v[size_t(c) * l.h * l.w + i]), 0.5f + 1e-6f);
  // Grey images: L = value, RG = BY = 0.
  Image grey(16, 16, 1, 0.3f);
  const auto h = image_features(grey);
  EXPECT_NEAR(h[0].at(0, 2, 2), 0.3, 1e-6);
  EXPECT_EQ(h[0].at(1, 2, 2), 0.f);
}

TEST(LpipsProxy, FormulaOnHandMadeFeatures) {
  // Two layers: 1x1 with 2 channels, 1x2 with 2 channels.
  FeatureMap a1(2, 1, 1), b1(2, 1, 1), a2(2, 1, 2), b2(2, 1, 2);
  a1.v = {1, 0};
  b1.v = {0, 1};  // orthogonal unit vectors: |n_a - n_b|^2 = 2
  a2.v = {3, 1, 0, 0};  // (C, H, W): positions (3, 0) and (1, 0)
  b2.v = {1, 0, 0, 2};  // positions (1, 0) and (0, 2): position 0 is a rescaling (0), position 1 orthogonal (2)
  EXPECT_NEAR(lpips_distance({a1}, {b1}), 2.0, 1e-9);  // eps 1e-10 in the norm
  EXPECT_NEAR(lpips_distance({a2}, {b2}), (0.0 + 2.0) / 2, 1e-9);  // spatial mean
  EXPECT_NEAR(lpips_distance({a1, a2}, {b1, b2}), 3.0, 1e-9);      // sum over layers
  FeatureMap z(2, 1, 1);  // an all-zero feature vector normalises to 0 (eps), distance |n_b|^2 = 1
  EXPECT_NEAR(lpips_distance({z}, {b1}), 1.0, 1e-9);

  Rng rng(4);
  const Image im = testing::render(testing::random_scene(rng, 24, 24), 24, 24);
  const Image bl = testing::blur(im, 1.0);
  EXPECT_NEAR(lpips_proxy(im, im), 0.0, 1e-20);  // FMA contraction may leave 1e-33
  EXPECT_NEAR(lpips_proxy(im, bl), lpips_proxy(bl, im), 1e-12);
  EXPECT_GT(lpips_proxy(im, bl), 1e-3);
  EXPECT_LT(lpips_proxy(im, bl), 12.0);  // at most 4 per layer
}

TEST(FvdProxy, ClipFeaturesShapeAndErrors) {
  Rng rng(5);
  const testing::Scene s = testing::random_scene(rng, 16, 16);
  const Clip clip = testing::render_clip(s, 16, 16, 4);
  const Eigen::VectorXd f = clip_features(clip, "clip");
  EXPECT_EQ(f.size(), kClipFeatureDim);
  EXPECT_TRUE(f.allFinite());
  // A static clip has (log) zero motion: the motion features sit at log(1e-3).
  const Clip still(3, clip[0]);
  const Eigen::VectorXd g = clip_features(still, "still");
  for (int i = 36; i < kClipFeatureDim; ++i) EXPECT_NEAR(g[i], std::log(1e-3), 1e-9) << i;
  EXPECT_NE(error_of([&] { clip_features(Clip(1, clip[0]), "one.mp4"); }).find("one.mp4: 1 frame(s)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { fit_gaussian(Eigen::MatrixXd::Ones(1, 4), "a.npy"); }).find("a.npy: 1 sample(s)"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              frechet_distance(Eigen::MatrixXd::Ones(3, 4), "a.npy", Eigen::MatrixXd::Ones(3, 5), "b.npy");
            }).find("b.npy: 5 features per sample but a.npy has 4"),
            std::string::npos);
}

TEST(ImageIo, ErrorsNameTheFile) {
  const std::string bad = fixture("not_image.png"), missing = fixture("missing.png");
  EXPECT_NE(error_of([&] { load_image(bad); }).find(bad + ": not an image"), std::string::npos);
  EXPECT_NE(error_of([&] { load_image(missing); }).find(missing + ": no such file"), std::string::npos);
  const Image a = load_image(fixture("img0_a.png")), b = load_image(fixture("img1_a.png"));
  EXPECT_EQ(a.size_str(), "48x64x3");
  EXPECT_NE(error_of([&] { check_same_size(a, "a.png", b, "b.png"); }).find("b.png: size 29x37x3 differs from a.png"),
            std::string::npos);
  // Grey PNGs come back as RGB with equal channels.
  const Image g = load_image(fixture("grey_a.png"));
  EXPECT_EQ(g.c, 3);
  EXPECT_EQ(g.at(5, 5, 0), g.at(5, 5, 2));
}

TEST(VideoIo, FramesFoldersAndMp4RoundTrip) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rynn_eval_video_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  Rng rng(6);
  const Clip clip = testing::render_clip(testing::random_scene(rng, 32, 48), 32, 48, 6);
  write_frame_folder((dir / "ep0").string(), clip);
  write_mp4((dir / "ep1.mp4").string(), clip);
  const Clip png = read_video((dir / "ep0").string());
  ASSERT_EQ(png.size(), clip.size());
  for (size_t t = 0; t < clip.size(); ++t) EXPECT_GT(psnr(png[t], clip[t]), 48.0);  // 8-bit rounding only
  const Clip mp4 = read_video((dir / "ep1.mp4").string());
  ASSERT_EQ(mp4.size(), clip.size());
  EXPECT_EQ(mp4[0].size_str(), "32x48x3");
  for (size_t t = 0; t < clip.size(); ++t) EXPECT_GT(psnr(mp4[t], clip[t]), 20.0) << "lossy but close";
  const auto list = list_videos(dir.string());
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list.begin()->first, "ep0");
  // Errors: an empty folder, a file that is not a video, two entries with one name.
  fs::create_directories(dir / "sub" / "empty");
  EXPECT_NE(error_of([&] { read_video((dir / "sub" / "empty").string()); }).find("has no .png frames"),
            std::string::npos);
  fs::copy_file(fixture("not_image.png"), dir / "sub" / "junk.mp4");
  EXPECT_NE(error_of([&] { read_video((dir / "sub" / "junk.mp4").string()); }).find("junk.mp4: not a readable video"),
            std::string::npos);
  fs::create_directories(dir / "sub" / "junk");
  EXPECT_NE(error_of([&] { list_videos((dir / "sub").string()); }).find("two videos named 'junk'"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rynn::eval
