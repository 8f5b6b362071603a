#pragma once
// `rynn sweep`: one base run config and a grid (or a list) of overrides; each point is a run of the ordinary
// trainer, evaluated afterwards, and the sweep ends with one table (a row per run, metrics as columns).
//
// Sweep file (YAML):
//   base: ../small/spatial_continuous.yaml   # run config, relative to the sweep file
//   name: wm_data                            # the sweep directory <out_dir>/<name>/
//   out_dir: runs                            # optional (default: the base config's out_dir)
//   overrides: {eval.trials: 20}             # optional, given to every run
//   grid: {train.wm_ratio: [0.0, 0.5]}       # cartesian product, first key outermost ...
//   runs:                                    # ... or an explicit list (exactly one of grid / runs)
//     - {name: vla_only, overrides: {train.wm_ratio: 0.0}}
//
// Layout: <out_dir>/<sweep>/<run>/ is an ordinary run directory (config.yaml, metrics.jsonl, checkpoints/,
// report.json) plus sweep.json (what the sweep did and how long it took) and train.log / eval.log;
// <out_dir>/<sweep>/table.{md,csv}. The table is built from those files alone, so a sweep run again (or run on
// several MPI ranks) writes the same table. This file knows nothing about eval/ (train/ may not use it): the
// caller hands in how to train and how to evaluate one run (apps/sweep.cpp runs `rynn train` / `rynn eval`).
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "train/run_config.h"

namespace rynn::train {

using Override = std::pair<std::string, std::string>;  // "train.wm_ratio", "0.5" (a YAML scalar or flow list)

struct SweepRun {
  std::string name;                 // <sweep>-<key>=<value>-... (or <sweep>-<name> for a named runs: entry)
  std::string dir;                  // <out_dir>/<sweep>/<name>
  std::vector<Override> own;        // this run's grid point / runs: entry
  std::vector<std::string> config_args;  // every "key=value" given to the base config, in order
  RunConfig cfg;                    // resolved (validated) config
};

struct SweepSpec {
  std::string file;     // the sweep file
  std::string base;     // the run config, as a path usable from the working directory
  std::string name;
  std::string out_dir;
  std::string dir;      // <out_dir>/<name>
  std::vector<std::string> keys;  // the override keys: table columns, in file order
  std::vector<SweepRun> runs;
};

// Reads a sweep file. `cli` are command-line "key=value": name= and out_dir= set the sweep's own fields, any
// other key is given to every run (after the file's overrides:, before the run's own; a key the grid varies is an
// error). Every run's config is resolved here, so an unknown key, a wrong type, an empty grid or a duplicate run
// name is one rynn::Error naming the sweep file (and line) before any run starts.
SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& cli = {});

// Where a run directory stands.
struct RunState {
  int64_t step = 0;        // latest complete checkpoint (0: none)
  bool trained = false;    // step == train.steps
  bool evaluated = false;  // report.json from this sweep for that step with the config's eval.trials
  std::string mismatch;    // non-empty: the directory holds a run of another config (it is left alone)
};
RunState inspect_run(const SweepRun& run);

// What the sweep did to a run, kept in <run>/sweep.json.
struct RunRecord {
  std::string train = "";  // "" (not yet) | ok | failed
  std::string eval = "";   // "" | ok | failed
  std::string message;     // the error of a failed step
  double train_s = -1, eval_s = -1;  // wall seconds of the last successful train / eval (-1: unknown)
  int64_t eval_step = -1, eval_trials = -1;
};
RunRecord read_record(const std::string& run_dir);
void write_record(const std::string& run_dir, const RunRecord& r);

// One step done by the caller: ok, or the reason it failed.
struct StepResult {
  bool ok = false;
  std::string message;
};
struct SweepHooks {
  std::function<StepResult(const SweepRun&, bool resume)> train;
  std::function<StepResult(const SweepRun&)> eval;
};
struct SweepOptions {
  bool eval = true;     // false: --no-eval
  bool quiet = false;   // no progress lines on stderr
  std::string label = "sweep";  // progress line prefix ("sweep rank 1" under MPI)
  bool tables = false;  // rewrite table.{md,csv} after each run (one writer: the root rank), so a stopped sweep has them
};
struct RunOutcome {
  std::string run;
  std::string train;  // trained | resumed | skipped | failed | stale
  std::string eval;   // evaluated | skipped | failed | off | -
};
// Runs `which` (indices into spec.runs) one after another; a failed run is recorded and the next one starts.
// Progress lines "[sweep i/n] run: ..." go to stderr.
std::vector<RunOutcome> run_sweep(const SweepSpec& spec, const std::vector<size_t>& which, const SweepHooks& hooks,
                                  const SweepOptions& opt);

// `rynn sweep --only a,b`: the runs named (a runs: entry's name, "discrete_k5", or the whole run name,
// "chunk_t0-discrete_k5"), as indices in file order. An unknown or repeated name, or none, is one rynn::Error
// naming the sweep file and listing its runs.
std::vector<size_t> select_runs(const SweepSpec& spec, const std::string& names);

// The table: one row per run, columns run, the override keys, status, then metric_columns().
const std::vector<std::string>& metric_columns();
struct SweepRow {
  std::string run;
  std::vector<std::string> values;  // resolved value of each spec.keys entry
  std::string status;               // ok | trained (not evaluated) | failed: ... | not run
  std::map<std::string, double> metrics;  // absent: unknown
};
SweepRow collect_row(const SweepSpec& spec, const SweepRun& run);
// Writes <spec.dir>/table.csv and table.md (atomically); returns the rows.
std::vector<SweepRow> write_sweep_tables(const SweepSpec& spec);

}  // namespace rynn::train
