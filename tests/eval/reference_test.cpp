// PSNR, SSIM and the Frechet distance against the numbers skimage / SciPy compute on committed fixtures
// (tests/reference/eval_make_fixtures.py -> tests/fixtures/eval/expected.json).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eval/frechet.h"
#include "eval/image.h"
#include "eval/npy.h"
#include "eval/psnr.h"
#include "eval/ssim.h"

namespace rynn::eval {
namespace {

std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/eval/" + name; }

nlohmann::json expected() {
  std::ifstream f(fixture("expected.json"));
  EXPECT_TRUE(f.good()) << "run tests/reference/eval_make_fixtures.py";
  return nlohmann::json::parse(f);
}

// A PNG through load_image, or an (H, W, C) .npy.
Image load(const std::string& name) {
  if (name.size() > 4 && name.substr(name.size() - 4) == ".png") return load_image(fixture(name));
  NpyArray a = read_npy(fixture(name));
  EXPECT_EQ(a.shape.size(), 3u) << name;
  Image img(int(a.shape[0]), int(a.shape[1]), int(a.shape[2]));
  for (size_t i = 0; i < a.data.size(); ++i) img.px[i] = float(a.data[i]);
  return img;
}

TEST(EvalReference, PsnrAndSsimEqualScikitImage) {
  const auto exp = expected();
  ASSERT_GE(exp["image_pairs"].size(), 6u);
  for (const auto& p : exp["image_pairs"]) {
    const std::string an = p["a"], bn = p["b"];
    const Image a = load(an), b = load(bn);
    SCOPED_TRACE(an + " vs " + bn + " (" + a.size_str() + ")");
    EXPECT_NEAR(psnr(a, b), double(p["psnr"]), 1e-4);
    EXPECT_NEAR(ssim(a, b), double(p["ssim"]), 1e-4);
    // Tighter than the promise: the only difference left is rynn's float32 pixel storage (k/255 rounded).
    EXPECT_NEAR(ssim(a, b), double(p["ssim"]), 1e-7);
    EXPECT_NEAR(ssim(b, a), double(p["ssim"]), 1e-7);  // symmetric
  }
}

// The valid crop matters: an SSIM that averaged over the whole reflect-padded map (or used an 7x7 or
// 11x11 box window, or sample covariance) differs from skimage by far more than 1e-4 on these pairs.
TEST(EvalReference, SsimWindowIsSkimages) {
  SsimOptions o;
  EXPECT_EQ(ssim_radius(o), 5);  // int(3.5 * 1.5 + 0.5): an 11-tap window
  const auto exp = expected();
  const auto& p = exp["image_pairs"][0];
  const Image a = load(p["a"]), b = load(p["b"]);
  SsimOptions wider;
  wider.truncate = 4.0;  // scipy's default truncate: radius 6, a 13-tap window
  EXPECT_GT(std::abs(ssim(a, b, wider) - double(p["ssim"])), 1e-3);
}

TEST(EvalReference, FrechetEqualsScipySqrtmFormula) {
  const auto exp = expected();
  ASSERT_GE(exp["frechet"].size(), 4u);
  for (const auto& c : exp["frechet"]) {
    const std::string xn = c["x"], yn = c["y"];
    SCOPED_TRACE(xn + " vs " + yn);
    const Eigen::MatrixXd x = read_npy_matrix(fixture(xn)), y = read_npy_matrix(fixture(yn));
    const double fd = frechet_distance(x, xn, y, yn);
    const double eigh = c["eigh"], sc = c["scipy"];
    // Singular covariances (N < D): the ~20 zero eigenvalues come out as +-1e-14 and their clamped square
    // roots (~1e-7 each) limit the agreement to about 1e-8 relative.
    const double tol = c["full_rank"] ? 1e-9 : 1e-8;
    EXPECT_NEAR(fd, eigh, tol * eigh);  // the same stable formula written independently in numpy
    EXPECT_NEAR(fd, sc, 1e-6 * sc);     // the promise: scipy's sqrtm(S1 S2) formula
    const double back = frechet_distance(y, yn, x, xn);  // symmetric
    EXPECT_NEAR(back, fd, tol * fd);
  }
}

TEST(EvalReference, FrechetOfASetWithItselfIsZero) {
  const Eigen::MatrixXd x = read_npy_matrix(fixture("fd_b_x.npy"));
  EXPECT_NEAR(frechet_distance(x, "x", x, "x"), 0.0, 1e-9);
  // A pure shift adds exactly |delta mu|^2.
  Eigen::MatrixXd y = x;
  y.col(3).array() += 0.5;
  y.col(7).array() -= 1.5;
  EXPECT_NEAR(frechet_distance(x, "x", y, "y"), 0.25 + 2.25, 1e-8);
}

}  // namespace
}  // namespace rynn::eval
