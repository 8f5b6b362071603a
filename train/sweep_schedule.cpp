#include "train/sweep_schedule.h"

#include <set>

#include "core/check.h"
#include "train/dataset.h"
#include "train/trainer.h"

namespace rynn::train {

std::vector<std::string> first_use_missing(const RunConfig& cfg) {
  std::vector<std::string> out;
  if (!dataset_present(cfg.data.path)) out.push_back("data " + cfg.data.path);
  if (!image_tokenizer_present(cfg)) out.push_back("vq " + vq_dir(cfg));
  return out;
}

SweepSchedule schedule_sweep(const SweepSpec& spec, int world,
                             const std::function<std::vector<std::string>(const RunConfig&)>& missing,
                             const std::vector<size_t>& which) {
  RYNN_CHECK(world >= 1) << "schedule_sweep: world " << world;
  std::vector<size_t> todo = which;
  if (todo.empty())
    for (size_t i = 0; i < spec.runs.size(); ++i) todo.push_back(i);
  for (size_t i : todo) RYNN_CHECK(i < spec.runs.size()) << "schedule_sweep: run " << i << " of " << spec.runs.size();
  SweepSchedule s;
  s.per_rank.resize(world);
  if (world > 1) {
    std::vector<std::vector<std::string>> need(todo.size());
    for (size_t k = 0; k < todo.size(); ++k) need[k] = missing(spec.runs[todo[k]].cfg);
    std::set<std::string> made;  // products a finished wave has made
    auto ready = [&](size_t k) {
      for (auto& p : need[k])
        if (!made.count(p)) return false;
      return true;
    };
    std::vector<bool> placed(todo.size(), false);
    for (;;) {
      // A wave: in file order, every run that would make something not made yet and shares nothing it makes
      // with a run already in the wave; then runs with everything made, to keep idle ranks busy.
      std::vector<size_t> wave;
      std::set<std::string> claimed;
      for (size_t k = 0; k < todo.size(); ++k) {
        if (placed[k] || ready(k)) continue;
        bool clash = false;
        for (auto& p : need[k]) clash = clash || claimed.count(p) > 0;
        if (clash) continue;
        for (auto& p : need[k])
          if (!made.count(p)) claimed.insert(p);
        wave.push_back(k);
      }
      if (wave.empty()) break;
      for (size_t k = 0; k < todo.size() && wave.size() % world != 0; ++k)
        if (!placed[k] && ready(k)) wave.push_back(k);  // never in the wave yet: its first pass skips ready runs
      std::vector<std::vector<size_t>> per_rank(world);
      for (size_t j = 0; j < wave.size(); ++j) {
        per_rank[j % world].push_back(todo[wave[j]]);
        placed[wave[j]] = true;
      }
      s.waves.push_back(per_rank);
      made.insert(claimed.begin(), claimed.end());
    }
    std::vector<size_t> rest;
    for (size_t k = 0; k < todo.size(); ++k)
      if (!placed[k]) rest.push_back(todo[k]);
    todo = rest;
  }
  for (size_t k = 0; k < todo.size(); ++k) s.per_rank[k % world].push_back(todo[k]);
  return s;
}

}  // namespace rynn::train
