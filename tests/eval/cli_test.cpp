// `rynn metrics images|videos|frechet` through the executable ($RYNN_BIN): JSON on stdout equal to the
// library / skimage / scipy numbers, and one clear `error: <file>: ...` line with exit 1 for bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "eval/lpips_proxy.h"
#include "eval/psnr.h"
#include "eval/video_io.h"
#include "eval/video_metrics.h"
#include "tests/eval/synthetic.h"

namespace rynn::eval {
namespace {

namespace fs = std::filesystem;

std::string fixture(const std::string& name) { return std::string(RYNN_SOURCE_DIR) + "/tests/fixtures/eval/" + name; }

struct Result {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

const fs::path& scratch() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / ("rynn_eval_cli_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

Result rynn(const std::vector<std::string>& args) {
  const char* bin = std::getenv("RYNN_BIN");
  EXPECT_NE(bin, nullptr) << "RYNN_BIN is not set";
  std::string cmd = std::string("'") + (bin ? bin : "rynn") + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  const fs::path out = scratch() / "stdout.txt", err = scratch() / "stderr.txt";
  cmd += " > '" + out.string() + "' 2> '" + err.string() + "'";
  Result r;
  const int st = std::system(cmd.c_str());
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Exit 1 and exactly one stderr line "error: ..." containing `needle`.
void expect_error(const std::vector<std::string>& args, const std::string& needle) {
  const Result r = rynn(args);
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "wanted '" << needle << "' in: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

nlohmann::json expected() {
  std::ifstream f(fixture("expected.json"));
  return nlohmann::json::parse(f);
}

TEST(MetricsCli, ImagesMatchSkimageAndTheLibrary) {
  const auto exp = expected();
  for (int i = 2; i < 4; ++i) {  // two PNG pairs (RGB, grey); every pair is checked in eval_reference_test
    const auto& p = exp["image_pairs"][i];
    const std::string a = fixture(p["a"]), b = fixture(p["b"]);
    const Result r = rynn({"metrics", "images", a, b});
    ASSERT_EQ(r.rc, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(double(j["psnr"]), double(p["psnr"]), 1e-4) << a;
    EXPECT_NEAR(double(j["ssim"]), double(p["ssim"]), 1e-4) << a;
    EXPECT_NEAR(double(j["lpips_proxy"]), lpips_proxy(load_image(a), load_image(b)), 1e-12) << a;
    EXPECT_GT(double(j["lpips_proxy"]), 0.0);
  }
  const Result same = rynn({"metrics", "images", fixture("img0_a.png"), fixture("img0_a.png")});
  ASSERT_EQ(same.rc, 0) << same.err;
  const auto j = nlohmann::json::parse(same.out);
  EXPECT_EQ(double(j["psnr"]), 100.0);
  EXPECT_NEAR(double(j["ssim"]), 1.0, 1e-12);
  EXPECT_NEAR(double(j["lpips_proxy"]), 0.0, 1e-20);
}

TEST(MetricsCli, ImagesBadInput) {
  expect_error({"metrics", "images", fixture("img0_a.png"), fixture("img1_a.png")},
               fixture("img1_a.png") + ": size 29x37x3 differs from " + fixture("img0_a.png"));
  expect_error({"metrics", "images", fixture("img0_a.png"), fixture("not_image.png")},
               fixture("not_image.png") + ": not an image");
  expect_error({"metrics", "images", fixture("nope.png"), fixture("img0_a.png")}, fixture("nope.png") + ": no such file");
  expect_error({"metrics", "images", fixture("img0_a.png")}, "needs two images");
}

TEST(MetricsCli, FrechetMatchesScipy) {
  const auto exp = expected();
  ASSERT_EQ(exp["frechet"].size(), 4u);
  for (const auto& c : exp["frechet"]) {
    const Result r = rynn({"metrics", "frechet", fixture(c["x"]), fixture(c["y"])});
    ASSERT_EQ(r.rc, 0) << r.err;
    const double want = c["scipy"];
    EXPECT_NEAR(double(nlohmann::json::parse(r.out)["frechet"]), want, 1e-6 * want) << c["x"];
  }
}

TEST(MetricsCli, FrechetBadInput) {
  const std::string a = fixture("fd_a_x.npy");
  expect_error({"metrics", "frechet", a, fixture("bad_int32.npy")}, fixture("bad_int32.npy") + ": dtype '<i4'");
  expect_error({"metrics", "frechet", fixture("bad_rank3.npy"), a}, fixture("bad_rank3.npy") + ": expected a 2-D array");
  expect_error({"metrics", "frechet", a, fixture("bad_truncated.npy")}, fixture("bad_truncated.npy") + ": truncated");
  expect_error({"metrics", "frechet", fixture("one_row.npy"), a},
               fixture("one_row.npy") + ": 1 sample(s); a Frechet distance needs at least 2");
  expect_error({"metrics", "frechet", a, fixture("fd_b_x.npy")},
               fixture("fd_b_x.npy") + ": 32 features per sample but " + a + " has 8");
  expect_error({"metrics", "frechet", a, fixture("not_npy.npy")}, fixture("not_npy.npy") + ": not a .npy file");
}

// Three pairs (two PNG-frame folders and one mp4 each side); fake = real with noise.
struct VideoDirs {
  fs::path real, fake;
};

const VideoDirs& video_dirs() {
  static const VideoDirs d = [] {
    VideoDirs v{scratch() / "real", scratch() / "fake"};
    Rng rng(21);
    for (int i = 0; i < 3; ++i) {
      const Clip clip = testing::render_clip(testing::random_scene(rng, 24, 32), 24, 32, 5);
      Clip noisy;
      for (const Image& im : clip) noisy.push_back(testing::add_noise(im, 0.05, rng));
      const std::string name = "ep" + std::to_string(i);
      if (i < 2) {
        write_frame_folder((v.real / name).string(), clip);
        write_frame_folder((v.fake / name).string(), noisy);
      } else {
        write_mp4((v.real / (name + ".mp4")).string(), clip);
        write_mp4((v.fake / (name + ".mp4")).string(), noisy);
      }
    }
    return v;
  }();
  return d;
}

TEST(MetricsCli, VideosMatchTheLibrary) {
  const VideoDirs& d = video_dirs();
  const Result r = rynn({"metrics", "videos", "--real", d.real.string(), "--fake", d.fake.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(int(j["n"]), 3);
  // The library on the same files, and PSNR by hand from per-frame values.
  const VideoMetrics m = compare_video_dirs(d.real.string(), d.fake.string());
  EXPECT_EQ(m.frames, 15);
  EXPECT_NEAR(double(j["psnr"]), m.psnr, 1e-9);
  EXPECT_NEAR(double(j["ssim"]), m.ssim, 1e-9);
  EXPECT_NEAR(double(j["lpips_proxy"]), m.lpips_proxy, 1e-9);
  EXPECT_NEAR(double(j["fvd_proxy"]), m.fvd_proxy, 1e-9 * m.fvd_proxy);
  double psnr_sum = 0;
  for (const std::string name : {"ep0", "ep1", "ep2.mp4"}) {
    const Clip a = read_video((d.real / name).string()), b = read_video((d.fake / name).string());
    for (size_t t = 0; t < a.size(); ++t) psnr_sum += psnr(a[t], b[t]);
  }
  EXPECT_NEAR(double(j["psnr"]), psnr_sum / 15, 1e-9);
  EXPECT_GT(double(j["psnr"]), 20.0);  // noise 0.05 -> about 26 dB
  EXPECT_LT(double(j["psnr"]), 32.0);
  EXPECT_GT(double(j["fvd_proxy"]), 0.0);
  // A set against itself.
  const Result s = rynn({"metrics", "videos", "--real", d.real.string(), "--fake", d.real.string()});
  ASSERT_EQ(s.rc, 0) << s.err;
  const auto k = nlohmann::json::parse(s.out);
  EXPECT_EQ(double(k["psnr"]), 100.0);
  EXPECT_NEAR(double(k["ssim"]), 1.0, 1e-12);
  EXPECT_NEAR(double(k["fvd_proxy"]), 0.0, 1e-9);
}

TEST(MetricsCli, VideosBadInput) {
  const VideoDirs& d = video_dirs();
  const fs::path odd = scratch() / "odd", one = scratch() / "one", big = scratch() / "big";
  // Unpaired name.
  fs::create_directories(odd);
  fs::copy(d.fake / "ep0", odd / "ep0");
  fs::copy(d.fake / "ep1", odd / "ep9");
  fs::copy(d.fake / "ep2.mp4", odd / "ep2.mp4");
  expect_error({"metrics", "videos", "--real", d.real.string(), "--fake", odd.string()},
               odd.string() + ": no video named 'ep1'");
  // Frame count mismatch.
  fs::remove_all(odd / "ep9");
  fs::copy(d.fake / "ep1", odd / "ep1");
  fs::remove(odd / "ep1" / "frame_00004.png");
  expect_error({"metrics", "videos", "--real", d.real.string(), "--fake", odd.string()},
               (odd / "ep1").string() + ": 4 frames but " + (d.real / "ep1").string() + " has 5");
  // Frame size mismatch.
  Rng rng(3);
  const Clip large = testing::render_clip(testing::random_scene(rng, 30, 32), 30, 32, 5);
  fs::remove_all(odd / "ep1");
  write_frame_folder((odd / "ep1").string(), large);
  expect_error({"metrics", "videos", "--real", d.real.string(), "--fake", odd.string()}, "size 30x32x3 differs from");
  // Fewer than 2 pairs for fvd_proxy.
  fs::create_directories(one);
  fs::copy(d.real / "ep0", one / "ep0");
  expect_error({"metrics", "videos", "--real", one.string(), "--fake", one.string()}, "1 video pair(s)");
  // Not a video.
  fs::create_directories(big / "ep0");
  fs::copy_file(fixture("not_image.png"), big / "ep0" / "frame_0.png");
  fs::copy(one / "ep0", big / "ep1");
  fs::create_directories(scratch() / "one2");
  fs::copy(one / "ep0", scratch() / "one2" / "ep1");
  fs::copy(one / "ep0", scratch() / "one2" / "ep0");
  expect_error({"metrics", "videos", "--real", (scratch() / "one2").string(), "--fake", big.string()},
               (big / "ep0" / "frame_0.png").string() + ": not an image");
  expect_error({"metrics", "videos", "--real", d.real.string()}, "missing required option --fake");
  expect_error({"metrics", "videos", "--real", (scratch() / "none").string(), "--fake", d.real.string()},
               (scratch() / "none").string() + ": not a directory");
}

TEST(MetricsCli, HelpDescribesTheProxies) {
  const Result r = rynn({"metrics", "videos", "--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("not comparable with published FVD"), std::string::npos) << r.out;
}

// eval-expert end to end: the scripted expert solves its task, and stderr has the progress line (done episodes,
// successes) that a user watches during a long evaluation.
TEST(EvalExpertCli, SolvesTheTaskAndShowsProgress) {
  const fs::path out = scratch() / "expert";
  const Result r = rynn({"eval-expert", "--suite", "spatial", "--tasks", "0", "--trials", "2", "--res", "0", "--threads", "1",
                         "--out", out.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_DOUBLE_EQ(j.at("success_rate").get<double>(), 1.0) << j.dump();
  EXPECT_NE(r.err.find("eval spatial 2/2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2/2 success"), std::string::npos) << r.err;
  expect_error({"eval-expert", "--suite", "spatial", "--trials", "0", "--out", out.string()}, "--trials must be >= 1");
  expect_error({"eval-expert", "--suite", "spatial", "--tasks", "0,1x", "--out", out.string()}, "--tasks: '1x' is not an integer");
  // Range-checked before the narrowing to int (2^32 would wrap to task 0).
  expect_error({"eval-expert", "--suite", "spatial", "--tasks", "4294967296", "--out", out.string()},
               "suite 'spatial' has tasks 0..9, got 4294967296");
  expect_error({"eval-expert", "--suite", "spatial", "--tasks", "-1", "--out", out.string()}, "has tasks 0..9, got -1");
}

}  // namespace
}  // namespace rynn::eval
