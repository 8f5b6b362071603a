// needs: train
// rynn train CONFIG [key=value ...] [--out DIR] [--resume]
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "train/distributed.h"
#include "train/run_config.h"
#include "train/trainer.h"

namespace {

int run(const std::vector<std::string>& argv) {
  rynn::app::Args a("train", argv, {"--out", "--stop-after"}, {"--resume", "--help-config", "--quiet"});
  if (a.has("--help-config")) {
    rynn::train::RunConfig c;
    std::printf("%s", rynn::train::describe_config([&](rynn::train::ConfigVisitor& v) { c.visit(v); }).c_str());
    return 0;
  }
  if (a.positional().empty()) rynn::throw_error("rynn train: missing CONFIG (see rynn train --help)");
  std::vector<std::string> overrides(a.positional().begin() + 1, a.positional().end());
  rynn::train::RunConfig cfg = rynn::train::load_run_config(a.positional()[0], overrides);
  rynn::train::TrainOptions opt;
  opt.resume = a.has("--resume");
  opt.run_dir = a.get("--out", "");
  opt.stop_after = a.get_int("--stop-after", 0);
  opt.quiet = a.has("--quiet");
  opt.config_file = a.positional()[0];
  auto r = rynn::train::run_training(cfg, opt);
  nlohmann::json j{{"run_dir", r.run_dir}, {"steps", r.steps}, {"final_loss", r.final_loss}, {"seconds", r.seconds}};
  if (rynn::train::Distributed::get().is_root()) std::printf("%s\n", j.dump().c_str());  // one line under mpirun
  return 0;
}

RYNN_COMMAND("train", "train the action-world model from a config file",
             "usage: rynn train CONFIG [key.sub=value ...] [--out RUN_DIR] [--resume] [--quiet]\n"
             "       rynn train --help-config      every config key with its default\n"
             "Trains on the VLA/world-model mix with loss CE_action + CE_image + alpha * L1 and writes\n"
             "<out_dir>/<name>/ (or --out): config.yaml, metrics.jsonl, checkpoints/, plots/loss.png (and plots/l1_per_dim.png).\n"
             "Missing data (data.generate_suite) and a missing image tokenizer are made on first use.\n"
             "--resume continues the run from its last checkpoint to the same numbers as an uninterrupted run.\n"
             "Under mpirun -np R the global batch is split over R ranks (data parallel); rank 0 writes.\n"
             "--stop-after N stops after N steps of this process (for tests of resume).",
             run);

}  // namespace
