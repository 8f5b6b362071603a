// needs: eval sim
// rynn eval-expert: the closed-loop harness of eval/ with the scripted expert (or a random policy) instead
// of a trained model: a check of the benchmark itself and of the harness, with the same report files.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "core/rng.h"
#include "eval/report.h"
#include "eval/rollout_eval.h"
#include "sim/env.h"
#include "sim/expert.h"

namespace {

class RandomPolicy : public rynn::sim::Policy {
 public:
  RandomPolicy(uint64_t seed, int dim) : rng_(seed), dim_(dim) {}
  std::vector<float> act(const rynn::sim::Observation& obs) override {
    std::vector<float> a(dim_);
    for (int i = 0; i < dim_; ++i)  // Panda: uniform deltas; SO100: joint targets jittered around the state
      a[i] = dim_ == 7 ? float(rng_.uniform(-1, 1)) : obs.state[i] + float(rng_.uniform(-0.05, 0.05));
    return a;
  }

 private:
  rynn::Rng rng_;
  int dim_;
};

}  // namespace

RYNN_COMMAND("eval-expert", "closed-loop evaluation of the scripted expert (or a random policy) -> report",
             "usage: rynn eval-expert --suite S [--tasks 0,3] [--trials 50] [--policy expert|random] [--seed 0]\n"
             "                        [--res 128] [--threads 2] [--videos 0] --out DIR\n\n"
             "Runs the LIBERO protocol (fixed initial states 0..trials-1, 10 wait steps, the task's step limit)\n"
             "for each task and writes DIR/report.json, DIR/report.md, DIR/plots/ and DIR/videos/ (the first\n"
             "--videos trials of each task). Episode i uses policy seed --seed + i. --res 0 renders nothing\n"
             "(the expert needs no images; videos need --res > 0). Prints {\"success_rate\",\"suites\",\"hz\"}.",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("eval-expert", argv,
                                    {"--suite", "--tasks", "--trials", "--policy", "--seed", "--res", "--threads",
                                     "--videos", "--out"});
               const std::string suite = args.require("--suite"), out = args.require("--out");
               const std::string kind = args.get("--policy", "expert");
               if (kind != "expert" && kind != "random")
                 rynn::throw_error("rynn eval-expert: --policy must be expert or random, got '", kind, "'");
               rynn::eval::RolloutEvalOptions opt;
               opt.trials = static_cast<int>(args.get_int("--trials", 50));
               if (opt.trials < 1) rynn::throw_error("rynn eval-expert: --trials must be >= 1");
               opt.res = static_cast<int>(args.get_int("--res", 128));
               if (opt.res != 0 && (opt.res < 16 || opt.res > 1024))
                 rynn::throw_error("rynn eval-expert: --res must be 0 or in 16..1024, got ", opt.res);
               opt.threads = static_cast<int>(args.get_int("--threads", 2));
               opt.videos_per_task = static_cast<int>(args.get_int("--videos", 0));
               opt.video_dir = (std::filesystem::path(out) / "videos").string();
               opt.policy_per_episode = true;
               opt.progress = true;
               const uint64_t seed = static_cast<uint64_t>(args.get_int("--seed", 0));
               std::vector<int> tasks;
               const long n_tasks = static_cast<long>(rynn::sim::tasks(suite).size());  // throws for an unknown suite
               for (long id : args.get_int_list("--tasks", 0, n_tasks - 1, "suite '" + suite + "' has tasks"))
                 tasks.push_back(static_cast<int>(id));  // in range, so the cast keeps it
               rynn::eval::PolicyFactory factory = [&](const rynn::eval::PolicyRequest& r)
                   -> std::unique_ptr<rynn::sim::Policy> {
                 const uint64_t s = seed + static_cast<uint64_t>(r.init_index);
                 if (kind == "random") return std::make_unique<RandomPolicy>(s, r.task.action_dim);
                 return rynn::sim::make_expert(r.env, s);
               };
               rynn::eval::EvalReport rep;
               rep.run = out;
               rep.meta = {{"policy", kind}, {"seed", seed}, {"threads", opt.threads}};
               rep.rollout = opt;
               rep.suites.push_back(rynn::eval::evaluate_suite(suite, tasks, factory, opt));
               rynn::eval::write_report(out, rep);
               const auto& s = rep.suites.back();
               for (const auto& t : s.tasks)
                 std::fprintf(stderr, "%s\n", rynn::eval::task_line(suite, t).c_str());
               const nlohmann::json j = rynn::eval::report_json(rep);
               nlohmann::json summary = {{"success_rate", j["success_rate"]}, {"hz", j["hz"]},
                                         {"wall_s", s.wall_s}, {"out", out}};
               summary["suites"][suite] = {{"success_rate", s.mean_task_success},
                                           {"ci95", {s.stats.ci95.lo, s.stats.ci95.hi}},
                                           {"trials", s.stats.trials}};
               std::printf("%s\n", summary.dump().c_str());
               return 0;
             });
