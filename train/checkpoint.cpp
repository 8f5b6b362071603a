#include "train/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/check.h"
#include "core/text_file.h"
#include "core/safetensors.h"

namespace rynn::train {

namespace fs = std::filesystem;

namespace {
std::string step_name(int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step_%08lld", (long long)step);
  return buf;
}

std::vector<fs::path> complete_checkpoints(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (auto& e : fs::directory_iterator(dir)) {
    std::string n = e.path().filename().string();
    if (e.is_directory() && n.rfind("step_", 0) == 0 && n.find('.') == std::string::npos &&
        fs::exists(e.path() / "trainer.json"))
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::string save_checkpoint(const std::string& run_dir, const Checkpoint& c, int64_t keep_last) {
  fs::path root = fs::path(run_dir) / "checkpoints";
  fs::create_directories(root);
  fs::path final_dir = root / step_name(c.step);
  fs::path tmp = root / (step_name(c.step) + ".tmp");
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  save_safetensors((tmp / "model.safetensors").string(), c.weights, {{"format", "rynn"}, {"step", std::to_string(c.step)}});
  std::map<std::string, Tensor> opt(c.optimizer.begin(), c.optimizer.end());
  save_safetensors((tmp / "optimizer.safetensors").string(), opt);
  write_file_atomic((tmp / "config.yaml").string(), c.config_yaml);
  nlohmann::json t = c.trainer;
  t["step"] = c.step;
  write_file_atomic((tmp / "trainer.json").string(), t.dump(2) + "\n");  // last: marks the checkpoint complete
  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);
  auto all = complete_checkpoints(root);
  for (size_t i = 0; i + keep_last < all.size(); ++i) fs::remove_all(all[i]);
  return final_dir.string();
}

std::optional<std::string> latest_checkpoint(const std::string& run_dir) {
  auto all = complete_checkpoints(fs::path(run_dir) / "checkpoints");
  if (all.empty()) return std::nullopt;
  return all.back().string();
}

Checkpoint load_checkpoint(const std::string& path, bool with_optimizer) {
  fs::path dir = path;
  if (!fs::exists(dir / "trainer.json")) {
    auto latest = latest_checkpoint(path);
    if (!latest) throw_error(path, ": no checkpoint found (expected ", path, "/checkpoints/step_*/trainer.json)");
    dir = *latest;
  }
  Checkpoint c;
  try {
    c.trainer = nlohmann::json::parse(read_text_file((dir / "trainer.json").string()));
  } catch (const nlohmann::json::exception& e) {
    throw_error((dir / "trainer.json").string(), ": not valid JSON (", e.what(), ")");
  }
  if (!c.trainer.contains("step") || !c.trainer["step"].is_number_integer())
    throw_error((dir / "trainer.json").string(), ": missing step");
  c.step = c.trainer["step"].get<int64_t>();
  c.weights = load_safetensors((dir / "model.safetensors").string());
  if (with_optimizer) {
    auto o = load_safetensors((dir / "optimizer.safetensors").string());
    c.optimizer.assign(o.begin(), o.end());
  }
  c.config_yaml = read_text_file((dir / "config.yaml").string());
  return c;
}

}  // namespace rynn::train
