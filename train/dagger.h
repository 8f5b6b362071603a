#pragma once
// DAgger data (Ross, Gordon & Bagnell 2011) for a trained run: the run's policy drives the sim from fresh demo
// layouts while the scripted expert labels every step with what it would do there (sim::RolloutOptions::driver),
// so the episodes show the states the policy itself gets into (a grasp 4 cm off, a hover) with the expert's way
// out of them. Written as LIBERO files next to the run's own demos, for a run that fine-tunes on both
// (`train.init_from` the driving run, `data.path` the new directory).
#include <cstdint>
#include <string>
#include <vector>

#include "train/trainer.h"

namespace rynn::train {

struct DaggerOptions {
  std::vector<int64_t> tasks;   // empty: the run's data.tasks (all of the suite when those are empty)
  int64_t episodes = 40;        // driven episodes tried per task
  double expert_share = 0.5;    // a step runs the expert's action with this probability (DAgger's beta)
  uint64_t seed = 1;            // layouts sim::demo_init_index(seed, k): another seed than the demos' split_seed
  bool keep_failed = false;     // also write the episodes that did not succeed (their labels are still the expert's)
  std::string base;             // a LIBERO file or directory whose files are linked (else copied) in first ("": none)
  int threads = 1;              // cores for the policy's matmuls
  bool quiet = false;
};

struct DaggerTaskResult {
  int64_t task = 0;
  std::string name, file;
  int64_t tried = 0, succeeded = 0, written = 0, frames = 0;
  int64_t driven_steps = 0, steps = 0;  // steps that ran the policy's action, of all steps tried
};

// rynn::Error naming the option when opt.episodes < 1, opt.expert_share is outside 0..1 or opt.threads < 1.
void check(const DaggerOptions& opt);

// What a DAgger run will write, from the run's config alone (no model): the suite, the task ids, one file name per
// task, and opt.base's files. rynn::Error for a bad option (check(opt)), a run without data.generate_suite or with
// a non-Panda suite, a task id outside the suite, an out_dir that exists, a missing --base, or a --base file with
// the name this run would write. generate_dagger calls it; `rynn dagger` calls it before the model loads.
struct DaggerPlan {
  std::string suite;
  std::vector<int64_t> tasks;
  std::vector<std::string> files;       // <task name>_dagger<seed>.hdf5, one per task
  std::vector<std::string> base_files;  // opt.base's LIBERO files
};
DaggerPlan plan_dagger(const RunConfig& cfg, const std::string& run_dir, const std::string& out_dir,
                       const DaggerOptions& opt);

// Writes <out_dir>/<task name>_dagger<seed>.hdf5 per task (LIBERO layout, the expert's actions; none for a task with
// nothing to keep) and copies opt.base's files in beside them. out_dir must not exist: everything is written to
// out_dir.partial and renamed at the end, so a failure leaves no half dataset. rynn::Error on bad options, and
// when no task has an episode to keep (then nothing is written).
std::vector<DaggerTaskResult> generate_dagger(const LoadedRun& run, const std::string& out_dir, const DaggerOptions& opt);

}  // namespace rynn::train
