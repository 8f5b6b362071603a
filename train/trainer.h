#pragma once
// `rynn train`: the action-world model on the VLA/WM mix, loss CE_action + CE_image + alpha * L1, AdamW with
// warm-up and clipping, metrics.jsonl + progress bar, atomic checkpoints, exact --resume, MPI data parallel.
//
// Run directory <out_dir>/<name>/: config.yaml (resolved), split.json, tokenizer/, metrics.jsonl,
// checkpoints/step_*/, plots/loss.png.
#include <memory>
#include <string>
#include <vector>

#include "data/episode.h"
#include "data/sampler.h"
#include "nn/action_world_model.h"
#include "train/run_config.h"
#include "train/tokenizer_set.h"

namespace rynn::train {

struct TrainOptions {
  bool resume = false;
  std::string run_dir;       // overrides <out_dir>/<name>
  int64_t stop_after = 0;    // stop after this many steps in this process (tests); 0 = run to the end
  bool quiet = false;
  std::string config_file = "config";  // where cfg came from, for the errors that need the data to be read first
};

struct TrainResult {
  std::string run_dir;
  int64_t steps = 0;
  double final_loss = 0;
  double seconds = 0;
};

TrainResult run_training(const RunConfig& cfg, const TrainOptions& opt);

// Everything a trained run needs at inference: config, tokenizers, model (eval mode), episodes split.
struct LoadedRun {
  RunConfig cfg;
  std::string dir;
  int64_t step = 0;
  TokenizerSet tok;
  std::unique_ptr<nn::ActionWorldModel> model;
  std::vector<int64_t> train_episodes, val_episodes;
};
LoadedRun load_run(const std::string& run_dir);
// A run directory's config.yaml alone (what load_run reads first); rynn::Error when the directory has none.
RunConfig load_run_dir_config(const std::string& run_dir);

// The model of a config, sized for a vocabulary and action dimension.
// state_dim: the episodes' state size (used by the head when model.head_state).
nn::ActionWorldModelConfig model_config(const RunConfig& cfg, const tok::Vocab& vocab, int action_dim, int state_dim);
// The image tokenizer of a config: loads vq.dir, training it first when it is missing.
std::shared_ptr<const tok::ImageTokenizer> image_tokenizer_for(const RunConfig& cfg, const std::vector<data::Episode>* eps);
std::string vq_dir(const RunConfig& cfg);
// True when vq_dir(cfg) holds a trained image tokenizer (image_tokenizer_for would load it, not train it).
bool image_tokenizer_present(const RunConfig& cfg);
// The sampler's batch as the model takes it (world-model samples have no action prefix: prefix_len 0).
nn::ActionWorldModelBatch model_batch(const data::Batch& b);

}  // namespace rynn::train
