// needs: train eval
// rynn sweep SWEEP.yaml [--dry-run] [--no-eval] [key=value ...]: train each point of an ablation grid with
// `rynn train`, evaluate it with `rynn eval`, and write <out_dir>/<sweep>/table.{md,csv} (train/sweep.h).
// Each run is a child process of this same executable, so a run that fails (even by crashing) is reported in the
// table and the next one starts; its output goes to <run>/train.log and <run>/eval.log.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "train/distributed.h"
#include "train/sweep.h"
#include "train/sweep_schedule.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using rynn::train::StepResult;

// The last line of a log that reads like an error ("error: ...", "internal error: ..."), else "".
std::string last_error_line(const std::string& log) {
  std::ifstream in(log, std::ios::binary | std::ios::ate);
  if (!in) return "";
  std::streamoff size = in.tellg(), from = std::max<std::streamoff>(0, size - 65536);
  in.seekg(from);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  std::string found, line;
  for (char c : text + "\n") {
    if (c == '\n' || c == '\r') {
      if (line.find("error") != std::string::npos) found = line;
      line.clear();
    } else {
      line += c;
    }
  }
  return found;
}

// Runs `rynn <args...>` (this executable) with stdout and stderr appended to `log`. Under mpirun the child must not
// join the MPI job (it is a whole single-process run), so the launcher's variables are left out of its environment.
StepResult run_child(const std::vector<std::string>& args, const std::string& log) {
  // Spawned through /proc/self/exe, the child runs this very executable even when the file was rebuilt (replaced)
  // while the sweep ran: its path then reads "... (deleted)" and no longer names it. `exe` is only argv[0].
  std::string exe = fs::read_symlink("/proc/self/exe").string();
  int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return {false, log + ": cannot open (" + std::strerror(errno) + ")"};
  std::string head = "$ rynn";
  for (auto& a : args) head += " " + a;
  head += "\n";
  [[maybe_unused]] ssize_t w = ::write(fd, head.data(), head.size());
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string s = *e;
    bool launcher = false;
    for (const char* p : {"OMPI_", "PMIX_", "PMI_", "OPAL_", "HYDRA_"}) launcher |= s.rfind(p, 0) == 0;
    if (!launcher) env.push_back(s);
  }
  std::vector<char*> argv{exe.data()}, envp;
  std::vector<std::string> args_copy = args;
  for (auto& a : args_copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fd, 1);
  posix_spawn_file_actions_adddup2(&fa, fd, 2);
  posix_spawn_file_actions_addclose(&fa, fd);
  pid_t pid = 0;
  int err = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  ::close(fd);
  if (err != 0) return {false, "cannot start " + exe + ": " + std::strerror(err)};
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return {false, std::string("waitpid: ") + std::strerror(errno)};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {true, ""};
  std::string why = WIFSIGNALED(status) ? "killed by signal " + std::to_string(WTERMSIG(status))
                                        : "exit status " + std::to_string(WEXITSTATUS(status));
  std::string line = last_error_line(log);
  return {false, (line.empty() ? why : line + " (" + why + ")") + "; log " + log};
}

int run(const std::vector<std::string>& argv) {
  using namespace rynn;
  app::Args a("sweep", argv, {"--only"}, {"--dry-run", "--no-eval", "--quiet", "--table-only"});
  if (a.positional().empty()) throw_error("rynn sweep: missing SWEEP.yaml (see rynn sweep --help)");
  std::vector<std::string> cli(a.positional().begin() + 1, a.positional().end());
  train::SweepSpec spec = train::load_sweep(a.positional()[0], cli);
  train::Distributed& dist = train::Distributed::get();
  std::vector<size_t> only;  // empty: every run
  if (a.has("--only")) only = train::select_runs(spec, a.get("--only", ""));
  auto selected = [&](const std::string& run) {
    if (only.empty()) return true;
    for (size_t i : only)
      if (spec.runs[i].name == run) return true;
    return false;
  };

  if (a.has("--dry-run")) {
    if (!dist.is_root()) return 0;
    nlohmann::json runs = nlohmann::json::array();
    for (auto& r : spec.runs) {
      if (!selected(r.name)) continue;
      auto st = train::inspect_run(r);
      std::string state = !st.mismatch.empty() ? "stale"
                          : st.evaluated       ? "evaluated"
                          : st.trained         ? "trained"
                          : st.step > 0        ? "partial"
                                               : "new";
      nlohmann::json ov = nlohmann::json::object();
      for (auto& [k, v] : r.own) ov[k] = v;
      runs.push_back({{"run", r.name}, {"dir", r.dir}, {"overrides", ov}, {"state", state}, {"step", st.step},
                      {"steps", r.cfg.train.steps}});
      std::fprintf(stderr, "%-10s %s\n", state.c_str(), r.name.c_str());
    }
    nlohmann::json j{{"sweep", spec.name}, {"dir", spec.dir}, {"base", spec.base}, {"keys", spec.keys}, {"runs", runs}};
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }

  const bool table_only = a.has("--table-only");
  train::SweepHooks hooks;
  hooks.train = [&](const train::SweepRun& r, bool resume) {
    std::vector<std::string> args{"train", spec.base};
    args.insert(args.end(), r.config_args.begin(), r.config_args.end());
    args.insert(args.end(), {"--out", r.dir});
    if (resume) args.push_back("--resume");
    return run_child(args, (fs::path(r.dir) / "train.log").string());
  };
  hooks.eval = [&](const train::SweepRun& r) {
    return run_child({"eval", r.dir, "--trials", std::to_string(r.cfg.eval.trials)}, (fs::path(r.dir) / "eval.log").string());
  };
  train::SweepOptions opt;
  opt.eval = !a.has("--no-eval");
  opt.quiet = a.has("--quiet");
  opt.tables = dist.is_root();
  if (dist.world() > 1) opt.label = "sweep rank " + std::to_string(dist.rank());
  if (dist.is_root() && !opt.quiet)
    std::fprintf(stderr, "sweep %s: %zu runs into %s%s\n", spec.name.c_str(), only.empty() ? spec.runs.size() : only.size(),
                 spec.dir.c_str(),
                 dist.world() > 1 ? (" over " + std::to_string(dist.world()) + " ranks").c_str() : "");
  std::vector<train::RunOutcome> done;
  if (!table_only) {
    auto plan = train::schedule_sweep(spec, dist.world(), train::first_use_missing, only);
    dist.barrier();  // every rank has read the disk before any starts to write it: the same waves everywhere
    for (auto& wave : plan.waves) {
      for (auto& o : train::run_sweep(spec, wave[dist.rank()], hooks, opt)) done.push_back(o);
      dist.barrier();
    }
    for (auto& o : train::run_sweep(spec, plan.per_rank[dist.rank()], hooks, opt)) done.push_back(o);
    dist.barrier();
  }
  if (!dist.is_root()) return 0;

  auto rows = train::write_sweep_tables(spec);
  nlohmann::json runs = nlohmann::json::array();
  int bad = 0;
  for (auto& row : rows) {
    nlohmann::json j{{"run", row.run}, {"status", row.status}};
    for (auto& o : done)
      if (o.run == row.run) j["action"] = {{"train", o.train}, {"eval", o.eval}};
    for (auto& [k, v] : row.metrics) j[k] = v;
    runs.push_back(j);
    if (selected(row.run)) bad += !(row.status == "ok" || (row.status == "trained" && !opt.eval));
  }
  if (table_only) bad = 0;  // the table of a sweep in progress: unfinished rows are expected
  std::string md = (fs::path(spec.dir) / "table.md").string(), csv = (fs::path(spec.dir) / "table.csv").string();
  if (!opt.quiet) std::fprintf(stderr, "sweep %s: wrote %s and %s\n", spec.name.c_str(), md.c_str(), csv.c_str());
  nlohmann::json j{{"sweep", spec.name}, {"dir", spec.dir}, {"table_md", md}, {"table_csv", csv}, {"failed", bad}, {"runs", runs}};
  std::printf("%s\n", j.dump().c_str());
  if (bad) {
    std::fprintf(stderr, "error: rynn sweep: %d of %zu runs did not finish (see %s)\n", bad,
                 only.empty() ? rows.size() : only.size(), md.c_str());
    return 1;
  }
  return 0;
}

RYNN_COMMAND("sweep", "train, evaluate and tabulate an ablation grid of run configs",
             "usage: rynn sweep SWEEP.yaml [--only RUN,...] [--dry-run] [--no-eval] [--table-only] [--quiet] [key.sub=value ...]\n"
             "A sweep file names a base run config, a name and either a grid (cartesian product) or a list of runs:\n"
             "  base: ../small/spatial_continuous.yaml   # relative to the sweep file\n"
             "  name: wm_data                            # the sweep directory <out_dir>/<name>/\n"
             "  out_dir: runs                            # optional (default: the base config's out_dir)\n"
             "  overrides: {eval.trials: 20}             # optional, for every run\n"
             "  grid: {train.wm_ratio: [0.0, 0.5], sequence.chunk: [2, 5]}\n"
             "  # or  runs: [{name: vla_only, overrides: {train.wm_ratio: 0.0}}, ...]\n"
             "Each run <out_dir>/<sweep>/<sweep>-<key>=<value>-.../ is trained by `rynn train` (output in train.log),\n"
             "then evaluated by `rynn eval` with the config's eval.trials (eval.log). A run already trained to its\n"
             "last step is not trained again, and not evaluated again when its report is current; a run with a\n"
             "checkpoint short of the end is resumed; a directory holding another config is left alone and marked\n"
             "stale. A failed run is marked in the table and the others go on (exit status 1 at the end).\n"
             "Writes table.md and table.csv: a row per run, columns run, the override keys, status, success_rate,\n"
             "psnr, ssim, lpips_proxy, fvd_proxy, hz (policy actions/s), final_loss, train_s, eval_s, wall_s.\n"
             "key=value on the command line: name= and out_dir= set the sweep's; any other key is given to every run\n"
             "(after the file's overrides:); a key the sweep varies cannot be set this way.\n"
             "--dry-run lists the runs and their state (new, partial, trained, evaluated, stale) as JSON, doing nothing.\n"
             "The tables are rewritten after every run; --table-only writes them from what is on disk (a stopped or\n"
             "running sweep) without training or evaluating anything.\n"
             "--only RUN,... runs (and lists, with --dry-run) only those runs: a runs: entry's name or the whole run\n"
             "name; the table still has every run, and the exit status counts only these.\n"
             "--no-eval trains only. Runs go one after another; under `mpirun -np R rynn sweep ...` they are spread\n"
             "over the ranks (runs that make a data set or tokenizer on first use go in waves in which no two ranks make\n"
             "the same one, then rank r takes every R-th remaining run; every run is a single-process child); rank 0\n"
             "writes the table. The run directories must be on a file system all ranks see. On one 2-core machine,\n"
             "`mpirun -np 2 rynn sweep ... train.threads=1` trains ~1.5x the steps per second of one run at a time.",
             run);

}  // namespace
