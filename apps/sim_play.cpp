// needs: sim train
// rynn sim play: renders one episode of the scripted expert, or of a trained run's policy, to an mp4
// (front | wrist side by side).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "sim/env.h"
#include "sim/media.h"
#include "sim/rollout.h"
#include "train/model_policy.h"
#include "train/trainer.h"

RYNN_COMMAND("sim play", "render an expert (or trained policy) episode of a sim task to an mp4",
             "usage: rynn sim play --suite S --task I --out FILE.mp4 [--init 0] [--res 128] [--seed 0] [--policy RUN_DIR]\n"
             "       rynn sim play --contact-sheet FILE.png [--inits 2] [--res 128]\n\n"
             "Runs the task's scripted expert from evaluation initial state --init and writes the agentview and\n"
             "eye_in_hand frames side by side at 20 fps. Prints {\"success\",\"steps\",\"out\"} as JSON.\n"
             "  --policy RUN_DIR   a trained run's policy (its model.head, chunks executed open loop, after the\n"
             "                     run's eval.wait_steps no-op steps as in rynn eval) instead of the expert\n"
             "  --contact-sheet F  a PNG of the agentview first frames of every task (rows: suite x initial state)",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("sim play", argv,
                                    {"--suite", "--task", "--out", "--init", "--res", "--seed", "--policy", "--contact-sheet", "--inits"});
               if (args.has("--contact-sheet")) {
                 const int res = static_cast<int>(args.get_int("--res", 128)), inits = static_cast<int>(args.get_int("--inits", 2));
                 if (res < 16 || res > 512 || inits < 1 || inits > rynn::sim::kNumInitStates)
                   rynn::throw_error("rynn sim play: --res 16..512 and --inits 1..50");
                 std::vector<rynn::sim::Image> tiles;
                 size_t cols = 0;
                 for (const auto& s : rynn::sim::suite_names()) cols = std::max(cols, rynn::sim::tasks(s).size());
                 for (const auto& s : rynn::sim::suite_names()) {
                   const auto ts = rynn::sim::tasks(s);
                   std::vector<std::unique_ptr<rynn::sim::Env>> envs;
                   for (const auto& t : ts) envs.push_back(rynn::sim::Env::make(s, t.id, res));
                   for (int i = 0; i < inits; ++i)
                     for (size_t c = 0; c < cols; ++c) {
                       if (c >= envs.size()) {
                         tiles.push_back({res, res, std::vector<uint8_t>(static_cast<size_t>(res) * res * 3, 0)});
                         continue;
                       }
                       auto o = envs[c]->reset(i);
                       tiles.push_back({res, res, o.front});
                     }
                 }
                 const std::string png = args.get("--contact-sheet", "");
                 rynn::sim::write_png(png, rynn::sim::tile(tiles, static_cast<int>(cols)));
                 std::printf("%s\n", nlohmann::json{{"out", png}, {"tiles", tiles.size()}, {"columns", cols}}.dump().c_str());
                 return 0;
               }
               const std::string suite = args.require("--suite"), out = args.require("--out");
               const int task = static_cast<int>(args.get_int("--task", -1));
               if (task < 0 && !args.has("--task")) rynn::throw_error("rynn sim play: missing required option --task");
               std::unique_ptr<rynn::train::LoadedRun> run;
               if (args.has("--policy"))
                 run = std::make_unique<rynn::train::LoadedRun>(rynn::train::load_run(args.get("--policy", "")));
               // A policy sees frames rendered as in its training data (data.render_res) unless --res says otherwise.
               const int res = static_cast<int>(args.get_int("--res", run ? run->cfg.data.render_res : 128));
               if (res < 16 || res > 1024) rynn::throw_error("rynn sim play: --res must be in 16..1024, got ", res);
               auto env = rynn::sim::Env::make(suite, task, res);
               rynn::sim::RolloutOptions opt;
               opt.wait_steps = 0;
               std::unique_ptr<rynn::sim::Policy> policy;
               if (run) {
                 opt.wait_steps = static_cast<int>(run->cfg.eval.wait_steps);
                 policy = std::make_unique<rynn::train::ModelPolicy>(*run, env->info().instruction);
               } else {
                 policy = rynn::sim::make_expert(*env, static_cast<uint64_t>(args.get_int("--seed", 0)));
               }
               auto ep = rynn::sim::run_episode(*env, *policy, static_cast<int>(args.get_int("--init", 0)), opt);
               ep.obs.push_back(env->observe());  // the final frame
               rynn::sim::VideoWriter video(out, 2 * res, res, rynn::sim::kControlHz);
               for (const auto& o : ep.obs)
                 video.write(rynn::sim::hstack({o.height, o.width, o.front}, {o.height, o.width, o.wrist}));
               video.close();
               std::fprintf(stderr, "%s/%s init %d: %s after %d steps -> %s\n", suite.c_str(), env->info().name.c_str(),
                            ep.init_index, ep.success ? "success" : "failure", ep.length, out.c_str());
               std::printf("%s\n", nlohmann::json{{"success", ep.success}, {"steps", ep.length}, {"out", out}}.dump().c_str());
               return 0;
             });
