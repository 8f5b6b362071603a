// Data parallel over MPI (issue 7): `mpirun -np 2 rynn train configs/tiny.yaml` with global batch 8 (4 per rank)
// gives the same metrics.jsonl and the same final weights as one process with batch 8. Runs the real `rynn`
// (RYNN_BIN) under the real mpirun; skipped only when mpirun is not on PATH.
//
// Tolerances. The two runs do the same arithmetic on the same samples except that (a) gradients are summed in
// a different order (each rank's 4 samples, then the all-reduce, instead of one sum over 8) and (b) each rank
// pads its samples to its own longest one, which changes GEMM shapes and so their summation order. Both are
// float32 rounding (~1e-7 relative per sum); the loss rescaling of train/trainer.cpp is exact (tiny has no
// dropout; with dropout the ranks' masks differ from one process's, so such configs are not compared).
//  - metrics (loss terms, grad_norm, lr): 1e-5 relative. Measured: <= 2.4e-7 (two single processes also differ
//    by ~2e-7: the rounding of some kernel depends on stale pool memory: RYNN_POISON_MEMORY=1 changes step 1).
//  - weights: per tensor ||w2 - w1|| / ||w1|| <= 2e-4 after 20 AdamW steps. AdamW divides by sqrt(v), so a
//    relative gradient error e in an element with a small gradient moves it by up to lr * e per step; measured
//    up to 3.2e-5 (and 4.3e-5 between two single processes).
//  - attention key biases (*k_proj.bias): their exact gradient is 0 (softmax is invariant to adding the same
//    q.b to every score), so AdamW moves them by rounding noise, |g| ~ 1e-10 << eps = 1e-8, about
//    lr * |g| / eps per step; bounded by 1e-3 absolute (measured 6e-5), not relatively.
// A wrong sharding is far outside these: with both ranks taking the first half of each batch, step 1 already
// differs by 9e-3 (loss), 2e-2 (loss_l1), 2e-2 (grad_norm). Token counts are compared exactly (they do not
// catch that one: every sample of tiny has the same layout).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/safetensors.h"

namespace fs = std::filesystem;

namespace {

constexpr double kMetricTol = 1e-5;     // relative, see the header
constexpr double kWeightTol = 2e-4;     // ||difference|| / ||w|| per tensor
constexpr double kKeyBiasTol = 1e-3;    // absolute, tensors whose exact gradient is 0

std::string bin() { return std::getenv("RYNN_BIN") ? std::getenv("RYNN_BIN") : "rynn"; }
std::string src() { return RYNN_SOURCE_DIR; }
fs::path work() {
  static fs::path d = fs::temp_directory_path() / ("rynn_mpi_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string capture(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  pclose(p);
  return out;
}

int sh(const std::string& cmd, const fs::path& log) { return std::system((cmd + " > " + log.string() + " 2>&1").c_str()); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::vector<nlohmann::json> metrics(const fs::path& run) {
  std::vector<nlohmann::json> v;
  std::ifstream in(run / "metrics.jsonl");
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) v.push_back(nlohmann::json::parse(l));
  return v;
}

fs::path checkpoint(const fs::path& run, int step) {
  char name[32];
  std::snprintf(name, sizeof name, "step_%08d", step);
  return run / "checkpoints" / name;
}

}  // namespace

TEST(TrainMpi, TwoRanksEqualOneProcessWithTheSameGlobalBatch) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found";
  // Open MPI refuses root without --allow-run-as-root; --oversubscribe: 2 ranks even where fewer slots are
  // detected (cgroups); btl self,vader: shared memory only, no probing of network interfaces in a container.
  std::string mpirun = "mpirun -np 2";
  if (capture("mpirun --version").find("Open MPI") != std::string::npos)
    mpirun += " --allow-run-as-root --oversubscribe --mca btl self,vader";

  const std::string cfg = src() + "/configs/tiny.yaml";
  const std::string common = " out_dir=" + (work() / "runs").string() + " data.path=" + (work() / "data").string() +
                             " train.batch=8 train.threads=1 --quiet";
  // One process (also makes the demos and the image tokenizer both runs share).
  ASSERT_EQ(sh(bin() + " train " + cfg + common + " name=single", work() / "single.log"), 0) << slurp(work() / "single.log");
  ASSERT_EQ(sh(mpirun + " " + bin() + " train " + cfg + common + " name=mpi", work() / "mpi.log"), 0)
      << slurp(work() / "mpi.log");

  const fs::path one = work() / "runs" / "single", two = work() / "runs" / "mpi";
  // The checkpoint records the world size: the run really was data parallel (a rynn built without MPI would
  // run two independent single processes here).
  auto t1 = nlohmann::json::parse(slurp(checkpoint(one, 20) / "trainer.json"));
  auto t2 = nlohmann::json::parse(slurp(checkpoint(two, 20) / "trainer.json"));
  ASSERT_EQ(t1["world"].get<int>(), 1);
  ASSERT_EQ(t2["world"].get<int>(), 2) << "rynn was not built with MPI (RYNN_HAVE_MPI) or mpirun did not start ranks";
  EXPECT_EQ(t2["sampler"], t1["sampler"]);

  auto a = metrics(one), b = metrics(two);
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), a.size());  // rank 0 alone writes
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i]["step"], a[i]["step"]);
    // The same samples: the global token counts are identical.
    EXPECT_EQ(b[i]["action_tokens"], a[i]["action_tokens"]) << "step " << i + 1;
    EXPECT_EQ(b[i]["image_tokens"], a[i]["image_tokens"]) << "step " << i + 1;
    for (const char* k : {"loss", "loss_action", "loss_image", "loss_l1", "lr", "grad_norm"}) {
      double x = a[i][k].get<double>(), y = b[i][k].get<double>();
      double rel = std::fabs(x - y) / std::max(1e-12, std::fabs(x));
      worst = std::max(worst, rel);
      EXPECT_LE(rel, kMetricTol) << "step " << i + 1 << " " << k << ": one process " << x << ", two ranks " << y;
    }
  }
  std::printf("worst relative metric difference: %.3g\n", worst);
  // The losses moved: the comparison is over a run that trains, not a constant.
  EXPECT_LT(a.back()["loss"].get<double>(), 0.9 * a.front()["loss"].get<double>());

  auto wa = rynn::load_safetensors((checkpoint(one, 20) / "model.safetensors").string());
  auto wb = rynn::load_safetensors((checkpoint(two, 20) / "model.safetensors").string());
  ASSERT_EQ(wa.size(), wb.size());
  double worst_w = 0;
  for (auto& [name, x] : wa) {
    ASSERT_TRUE(wb.count(name)) << name;
    const rynn::Tensor& y = wb.at(name);
    ASSERT_EQ(x.numel(), y.numel()) << name;
    double sq_d = 0, sq_w = 0, maxd = 0;
    for (int64_t j = 0; j < x.numel(); ++j) {
      double d = (double)x.data()[j] - y.data()[j];
      sq_d += d * d;
      sq_w += (double)x.data()[j] * x.data()[j];
      maxd = std::max(maxd, std::fabs(d));
    }
    const bool key_bias = name.size() >= 11 && name.compare(name.size() - 11, 11, "k_proj.bias") == 0;
    if (key_bias) {
      EXPECT_LE(maxd, kKeyBiasTol) << name;
      continue;
    }
    double rel = std::sqrt(sq_d / std::max(1e-30, sq_w));
    worst_w = std::max(worst_w, rel);
    EXPECT_LE(rel, kWeightTol) << name << ": ||difference|| / ||w|| = " << rel << ", max |difference| " << maxd;
  }
  std::printf("worst weight difference (||d|| / ||w|| per tensor): %.3g over %zu tensors\n", worst_w, wa.size());

  // A batch that does not split over the ranks is one clear error, and the run it was pointed at keeps its
  // files (the trainer checks everything before it writes config.yaml).
  const std::string saved = slurp(two / "config.yaml");
  ASSERT_FALSE(saved.empty());
  const int rc = sh(mpirun + " " + bin() + " train " + cfg + common + " train.batch=3 name=mpi --resume", work() / "odd.log");
  EXPECT_NE(rc, 0);
  EXPECT_NE(slurp(work() / "odd.log").find("train.batch 3 must be divisible by the number of MPI ranks 2"), std::string::npos)
      << slurp(work() / "odd.log");
  EXPECT_EQ(slurp(two / "config.yaml"), saved);
  if (!::testing::Test::HasFailure()) fs::remove_all(work());  // kept for inspection otherwise
}

// `mpirun -np 2 rynn sweep`: runs on their own data sets make them side by side (one wave, a on rank 0 and b on
// rank 1), and a run on a data set another run makes (c, on a's) waits for it: c's training finds the demos and
// the tokenizer on disk. Every rank goes through the same waves, or the barriers would hang (ctest TIMEOUT).
TEST(TrainMpi, SweepMakesEachDataSetOnceAndRunsDistinctOnesSideBySide) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not found";
  std::string mpirun = "mpirun -np 2";
  if (capture("mpirun --version").find("Open MPI") != std::string::npos)
    mpirun += " --allow-run-as-root --oversubscribe --mca btl self,vader";
  const fs::path dir = work() / "sweep";
  fs::create_directories(dir);
  const fs::path file = dir / "su.yaml";
  std::ofstream(file) << "base: " << src() << "/configs/tiny.yaml\nname: su\nout_dir: " << (dir / "runs").string()
                      << "\noverrides: {train.steps: 2, train.ckpt_every: 2, train.threads: 1, vq.steps: 4, vq.val_every: 4}\n"
                      << "runs:\n  - {name: a, overrides: {data.path: " << (dir / "da").string() << "}}\n"
                      << "  - {name: b, overrides: {data.path: " << (dir / "db").string() << "}}\n"
                      << "  - {name: c, overrides: {data.path: " << (dir / "da").string() << ", train.lr: 0.001}}\n";
  const fs::path log = dir / "sweep.log";
  ASSERT_EQ(sh(mpirun + " " + bin() + " sweep " + file.string() + " --no-eval", log), 0) << slurp(log);
  const std::string out = slurp(log);
  EXPECT_NE(out.find("[sweep rank 1 1/1] su-b: training"), std::string::npos) << out;
  EXPECT_NE(out.find("[sweep rank 0 1/1] su-a: training"), std::string::npos) << out;
  EXPECT_NE(out.find("su-c: training"), std::string::npos) << out;
  const fs::path runs = dir / "runs" / "su";
  for (const char* r : {"su-a", "su-b"})
    EXPECT_NE(slurp(runs / r / "train.log").find("generating"), std::string::npos) << r << " made its data set";
  EXPECT_EQ(slurp(runs / "su-c" / "train.log").find("generating"), std::string::npos)
      << "su-c ran before su-a had made the data set:\n" << slurp(runs / "su-c" / "train.log");
  for (const char* r : {"su-a", "su-b", "su-c"}) EXPECT_TRUE(fs::exists(checkpoint(runs / r, 2))) << r;
  const std::string table = slurp(runs / "table.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4) << table;  // header + 3 rows
}
