// needs: sim data train
// rynn dagger: DAgger data for a trained run (train/dagger.h): its policy drives, the scripted expert labels.
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "train/dagger.h"

RYNN_COMMAND(
    "dagger", "DAgger data: a trained run's policy drives the sim, the scripted expert labels each step",
    "usage: rynn dagger RUN_DIR --out DIR [--episodes 40] [--expert-share 0.5] [--seed 1] [--tasks 0,1]\n"
    "                   [--base DATA] [--keep-failed] [--threads 1]\n\n"
    "DAgger (Ross et al. 2011): from fresh demo layouts of the run's suite (data.generate_suite), the run's\n"
    "policy (continuous head, 5-step chunks as `rynn eval` runs it) chooses what the arm does while the expert\n"
    "records what it would do at every step, so the episodes show the states the policy gets itself into with\n"
    "the expert's way out of them. Writes DIR/<task>_dagger<seed>.hdf5 per task (LIBERO layout); train on them\n"
    "with `train.init_from: RUN_DIR` and `data.path: DIR` (a next iteration: --base DIR, another --seed).\n"
    "  --episodes N      driven episodes tried per task (default 40)\n"
    "  --expert-share B  each step runs the expert's action instead with probability B (DAgger's beta;\n"
    "                    default 0.5; 0: the policy alone, 1: plain expert demos)\n"
    "  --seed S          layouts and expert seeds (as `rynn sim gen --seed`; default 1, so not the layouts of a\n"
    "                    run's demos made with data.split_seed 0)\n"
    "  --tasks 0,1       tasks of the suite (default: the run's data.tasks)\n"
    "  --base DATA       a LIBERO file or directory hard-linked (else copied) into DIR first (the run's own\n"
    "                    demos: its data.path), so DIR is the aggregate DAgger trains on\n"
    "  --keep-failed     also keep the episodes that did not succeed (default: successes only, as demos)\n"
    "  --threads N       cores for the policy (default 1)\n"
    "DIR must not exist (it is written as DIR.partial and renamed at the end). A JSON summary goes to stdout.",
    [](const std::vector<std::string>& argv) -> int {
      using namespace rynn;
      app::Args a("dagger", argv, {"--out", "--episodes", "--expert-share", "--seed", "--tasks", "--base", "--threads"},
                  {"--keep-failed"});
      if (a.positional().size() != 1) throw_error("rynn dagger: expected one RUN_DIR (see rynn dagger --help)");
      const auto t0 = std::chrono::steady_clock::now();
      const std::string out = a.require("--out");
      train::DaggerOptions opt;
      opt.episodes = a.get_int("--episodes", opt.episodes);
      opt.expert_share = a.get_double("--expert-share", opt.expert_share);
      const long seed = a.get_int("--seed", (long)opt.seed);
      if (seed < 0) throw_error("rynn dagger: --seed must be >= 0, got ", seed);
      opt.seed = (uint64_t)seed;
      for (long id : a.get_int_list("--tasks")) opt.tasks.push_back(id);
      opt.base = a.get("--base", "");
      opt.keep_failed = a.has("--keep-failed");
      opt.threads = (int)a.get_int("--threads", 1);
      // Every check that needs no model first, so a bad flag or task id costs no model load.
      train::plan_dagger(train::load_run_dir_config(a.positional()[0]), a.positional()[0], out, opt);
      train::LoadedRun run = train::load_run(a.positional()[0]);
      nlohmann::json summary = {{"run", run.dir}, {"checkpoint_step", run.step}, {"out", out}, {"seed", opt.seed},
                                {"expert_share", opt.expert_share}, {"tasks", nlohmann::json::array()}};
      for (const auto& r : train::generate_dagger(run, out, opt))
        summary["tasks"].push_back({{"id", r.task}, {"name", r.name}, {"file", r.file}, {"tried", r.tried},
                                    {"succeeded", r.succeeded}, {"written", r.written}, {"frames", r.frames},
                                    {"policy_step_share", r.steps ? double(r.driven_steps) / r.steps : 0.0}});
      summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%s\n", summary.dump().c_str());
      return 0;
    });
