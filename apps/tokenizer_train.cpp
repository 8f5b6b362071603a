// needs: train
// rynn tokenizer train CONFIG [key=value ...] [--resume]
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "train/dataset.h"
#include "train/run_config.h"
#include "train/trainer.h"
#include "train/vq_trainer.h"

namespace {

int run(const std::vector<std::string>& argv) {
  rynn::app::Args a("tokenizer train", argv, {"--out"}, {"--resume", "--quiet"});
  if (a.positional().empty()) rynn::throw_error("rynn tokenizer train: missing CONFIG (see --help)");
  std::vector<std::string> overrides(a.positional().begin() + 1, a.positional().end());
  auto cfg = rynn::train::load_run_config(a.positional()[0], overrides);
  rynn::train::ensure_dataset(cfg.data, a.positional()[0]);
  auto eps = rynn::train::load_episodes(cfg.data);
  std::string dir = a.get("--out", rynn::train::vq_dir(cfg));
  auto r = rynn::train::train_vq(cfg, eps, dir, {a.has("--resume"), a.has("--quiet")});
  nlohmann::json j{{"dir", r.dir}, {"steps", r.steps}, {"val_psnr", r.val_psnr},
                   {"val_detail_psnr", r.val_detail_psnr}, {"codebook_usage", r.codebook_usage},
                   {"seconds", r.seconds}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

RYNN_COMMAND("tokenizer train", "train the VQ-GAN image tokenizer on a config's frames",
             "usage: rynn tokenizer train CONFIG [key.sub=value ...] [--out DIR] [--resume] [--quiet]\n"
             "Trains on the front and wrist frames of the config's dataset (made first if data.generate_suite is\n"
             "set and data.path is empty), validates reconstruction PSNR and codebook usage every vq.val_every\n"
             "steps, and writes DIR (default: vq.dir, or tokenizer_<data>_<size> next to the data):\n"
             "vq.json, vq.safetensors, vq_train.json, vq_metrics.jsonl, recon.png (originals above reconstructions).\n"
             "--resume continues from DIR/train_state.",
             run);

}  // namespace
