#pragma once
// Checkpoints: <run>/checkpoints/step_00000100/{model.safetensors, optimizer.safetensors, trainer.json,
// config.yaml}. A checkpoint directory is written under a temporary name and renamed into place, so a
// killed run leaves either the whole checkpoint or none of it. Only the last `keep_last` are kept.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/tensor.h"

namespace rynn::train {

struct Checkpoint {
  int64_t step = 0;
  std::map<std::string, Tensor> weights;
  std::vector<std::pair<std::string, Tensor>> optimizer;
  nlohmann::json trainer;  // RNG state, sampler position, counters
  std::string config_yaml;
};

// Returns the directory written.
std::string save_checkpoint(const std::string& run_dir, const Checkpoint& c, int64_t keep_last);
// The newest complete checkpoint directory of a run, if any.
std::optional<std::string> latest_checkpoint(const std::string& run_dir);
// Loads a checkpoint directory (or a run directory: its latest). rynn::Error naming the path otherwise.
Checkpoint load_checkpoint(const std::string& path, bool with_optimizer = true);

}  // namespace rynn::train
