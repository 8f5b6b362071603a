// needs: train eval
// rynn eval RUN_DIR: closed-loop success rate, world-model metrics and action frequency of a trained run.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "core/safetensors.h"
#include "core/threading.h"
#include "eval/report.h"
#include "eval/rollout_eval.h"
#include "eval/wm_eval.h"
#include "train/open_loop.h"
#include "train/dataset.h"
#include "train/model_policy.h"
#include "train/trainer.h"
#include "train/wm_predictor.h"

namespace {

namespace fs = std::filesystem;

class Predictor : public rynn::eval::FramePredictor, public rynn::eval::FrameReference {
 public:
  explicit Predictor(const rynn::train::LoadedRun& run) : model_(run) {}
  std::vector<rynn::eval::RgbFrame> predict(const std::vector<rynn::eval::RgbFrame>& cur, const std::vector<float>& a) override {
    std::vector<std::vector<uint8_t>> in;
    for (auto& f : cur) in.push_back(f.rgb);
    auto out = model_.predict(in, a);
    std::vector<rynn::eval::RgbFrame> r;
    for (size_t i = 0; i < out.size(); ++i) r.push_back({cur[i].h, cur[i].w, out[i]});
    return r;
  }
  std::vector<rynn::eval::RgbFrame> reconstruct(const std::vector<rynn::eval::RgbFrame>& truth) override {
    std::vector<rynn::eval::RgbFrame> r;
    for (auto& f : truth) r.push_back({f.h, f.w, model_.reconstruct(f.rgb)});
    return r;
  }

 private:
  rynn::train::ModelFramePredictor model_;
};

int run(const std::vector<std::string>& argv) {
  using namespace rynn;
  app::Args a("eval", argv, {"--suite", "--tasks", "--trials", "--head", "--out", "--videos", "--replan", "--ensemble", "--threads", "--open-loop",
                                 "--open-loop-stride", "--open-loop-until", "--open-loop-dump", "--starts", "--decode", "--gripper"},
              {"--wm-only", "--policy-only", "--blind"});
  if (a.positional().size() != 1) throw_error("rynn eval: expected one RUN_DIR (see rynn eval --help)");
  const std::string starts = a.get("--starts", "eval");  // checked before any work
  if (starts != "eval" && starts != "train" && starts != "val")
    throw_error("rynn eval: --starts must be eval, train or val, got '", starts, "'");
  train::LoadedRun run = train::load_run(a.positional()[0]);
  const auto& cfg = run.cfg;
  std::string out = a.get("--out", run.dir);
  eval::EvalReport rep;
  rep.run = run.dir;
  std::string head = a.get("--head", cfg.model.head);
  if (head != "continuous" && head != "discrete") throw_error("rynn eval: --head must be continuous or discrete");
  std::string decode = a.get("--decode", "auto");
  if (decode != "auto" && decode != "parallel" && decode != "causal")
    throw_error("rynn eval: --decode must be auto, parallel or causal, got '", decode, "'");
  if (decode == "auto") decode.clear();
  if (!decode.empty() && head != "discrete")
    throw_error("rynn eval: --decode ", decode, ": only a discrete head decodes action blocks (this one is ", head, ")");
  rep.meta = {{"head", head}, {"chunk", cfg.sequence.chunk}, {"checkpoint_step", run.step},
              {"wrist", cfg.sequence.wrist}, {"state", cfg.sequence.state}, {"history", cfg.sequence.history},
              {"action_mask", cfg.sequence.action_mask}, {"blind", a.has("--blind")},
              {"action_decode", head == "discrete" ? train::decode_mode_name(train::decode_mode(cfg, decode)) : "continuous"}};
  // The closed loop's settings, checked before the datasets load and the open-loop probe runs.
  const int64_t trials = a.get_int("--trials", cfg.eval.trials);
  if (trials < 0) throw_error("rynn eval: --trials must be >= 0 (0: no closed loop), got ", trials);
  const bool closed_loop = !a.has("--wm-only") && trials > 0;
  std::string suite;
  std::vector<int> ids;  // empty: every task of the suite
  train::ModelPolicyOptions po;
  if (closed_loop) {
    suite = a.get("--suite", cfg.eval.suite.empty() ? cfg.data.generate_suite : cfg.eval.suite);
    if (suite.empty()) throw_error("rynn eval: no suite (pass --suite or set eval.suite)");
    const long n_tasks = (long)sim::tasks(suite).size();  // throws for an unknown suite
    const std::string range = "suite '" + suite + "' has tasks";
    if (a.has("--tasks")) {
      for (long id : a.get_int_list("--tasks", 0, n_tasks - 1, range)) ids.push_back((int)id);
    } else {
      for (int64_t id : cfg.eval.tasks.empty() ? cfg.data.tasks : cfg.eval.tasks) {
        if (id < 0 || id >= n_tasks)
          throw_error(run.dir, "/config.yaml: ", cfg.eval.tasks.empty() ? "data.tasks: " : "eval.tasks: ", range, " 0..",
                      n_tasks - 1, ", got ", id);
        ids.push_back((int)id);
      }
    }
    po.head = head;
    // --ensemble m given: temporal ensembling, with no re-planning unless --replan is given too (an error).
    po.ensemble = a.get_double("--ensemble", cfg.eval.ensemble);
    if (po.ensemble < 0 && po.ensemble != -1)
      throw_error("rynn eval: --ensemble (eval.ensemble) must be -1 (off) or >= 0, got ", po.ensemble);
    po.replan = a.get_int("--replan", a.has("--ensemble") ? 0 : cfg.eval.replan);
    if (po.ensemble >= 0 && po.replan > 0)
      throw_error("rynn eval: --ensemble predicts a chunk every step; it excludes --replan (eval.replan) ", po.replan);
  }
  nlohmann::json summary;
  std::vector<data::Episode> eps;
  auto episodes = [&]() -> const std::vector<data::Episode>& {
    if (eps.empty()) eps = train::load_episodes(cfg.data);
    return eps;
  };
  const int64_t n_open_loop = a.get_int("--open-loop", 4);
  if (n_open_loop < 0) throw_error("rynn eval: --open-loop must be >= 0 (0: skip), got ", n_open_loop);
  const int64_t ol_stride = a.get_int("--open-loop-stride", train::kOpenLoopStride);
  if (ol_stride < 1) throw_error("rynn eval: --open-loop-stride must be >= 1, got ", ol_stride);
  const int64_t ol_until = a.get_int("--open-loop-until", 0);
  if (ol_until < 0) throw_error("rynn eval: --open-loop-until must be >= 0 (0: the whole episode), got ", ol_until);
  // The gripper commands the policy may give: those of the training demos (levels), or LIBERO's -1 / +1.
  const std::string gripper = a.get("--gripper", "levels");
  if (gripper != "levels" && gripper != "binary")
    throw_error("rynn eval: --gripper must be levels or binary, got '", gripper, "'");
  std::vector<float> levels;
  if (gripper == "levels" && !a.has("--wm-only")) {
    if (fs::exists(cfg.data.path)) {
      // The levels need states and actions only; load the images now if a later stage reads them anyway (the
      // open-loop probe, --starts, the world-model rollouts), so no file is read twice.
      const bool images_later = n_open_loop > 0 || starts != "eval" || (!a.has("--policy-only") && cfg.eval.wm_episodes > 0);
      levels = train::gripper_levels(images_later ? episodes() : train::load_episodes(cfg.data, false), run.train_episodes);
    } else {
      std::fprintf(stderr, "warning: %s: no dataset, so the gripper is binary (-1 / +1)\n", cfg.data.path.c_str());
    }
  }
  rep.meta["gripper_levels"] = levels.empty() ? nlohmann::json("binary") : nlohmann::json(levels);
  // --threads: episodes in parallel in the closed loop, and the cores the open-loop probe and the world-model
  // rollouts may use (without it those take every core: a side-by-side evaluation passes --threads 1).
  const int64_t threads = a.get_int("--threads", 2);
  if (threads < 1) throw_error("rynn eval: --threads must be >= 1, got ", threads);
  const int stage_threads = a.has("--threads") ? (int)threads : 0;
  if (!a.has("--wm-only") && n_open_loop > 0) {
    // Open-loop action error on held-out and on training episodes (the same number of each, every task in turn).
    auto per_task = [&](const std::vector<int64_t>& v) { return train::spread_over_instructions(episodes(), v, n_open_loop); };
    set_num_threads(stage_threads);
    nlohmann::json ol;
    const std::string dump_path = a.get("--open-loop-dump", "");
    std::string dump;  // JSON lines: every compared chunk of the policy and of the median trajectory
    auto add_dump = [&](const char* split, const char* who, const train::OpenLoopStats& st) {
      for (const auto& r : st.records)
        dump += nlohmann::json{{"split", split}, {"predictor", who}, {"episode", r.episode}, {"t", r.t},
                               {"pred", r.pred}, {"truth", r.truth}}.dump() + "\n";
    };
    if (!fs::exists(cfg.data.path)) {  // a run directory copied without its dataset: the closed loop needs none
      std::fprintf(stderr, "warning: %s: no dataset, so no open-loop action error (--open-loop 0 silences this)\n",
                   cfg.data.path.c_str());
    } else {
      for (auto [name, split_ids] : {std::pair{"val", per_task(run.val_episodes)}, std::pair{"train", per_task(run.train_episodes)}}) {
        if (split_ids.empty()) continue;
        const auto st = train::open_loop_actions(run, episodes(), split_ids, ol_stride,
                                                 {head, 0, a.has("--blind"), decode, levels}, ol_until, !dump_path.empty());
        ol[name] = train::open_loop_json(st);
        ol[name]["episodes"] = split_ids;
        // The floor a policy must beat: the training episodes' median trajectory, blind to every observation.
        auto mo = train::open_loop_options(run, ol_stride, ol_until, levels);
        mo.keep_chunks = !dump_path.empty();
        auto mt = train::median_trajectory_error(episodes(), run.train_episodes, split_ids, *run.tok.action_bins, mo);
        add_dump(name, "policy", st);
        add_dump(name, "median_trajectory", mt);
        ol[name]["median_trajectory"] = {{"l1", mt.l1}, {"l1_first", mt.l1_first}, {"l1_per_dim", mt.l1_per_dim}};
      }
    }
    if (!dump_path.empty()) write_file_atomic(dump_path, dump);
    if (!ol.empty()) {
      rep.meta["open_loop"] = ol;
      summary["open_loop_l1"] = ol.contains("val") ? ol["val"]["l1"] : ol["train"]["l1"];
    }
  }
  if (closed_loop) {
    // One thread an episode: episodes run in parallel instead. Set here, after the open-loop probe (all cores),
    // or each episode's matmuls would spin on every core (6x slower with two evals side by side on 2 cores).
    set_num_threads(1);
    eval::RolloutEvalOptions ro;
    ro.trials = (int)trials;
    ro.wait_steps = (int)cfg.eval.wait_steps;
    ro.res = (int)cfg.data.render_res;
    ro.threads = (int)threads;
    ro.progress = true;
    ro.videos_per_task = (int)a.get_int("--videos", cfg.eval.videos);
    ro.video_dir = (fs::path(out) / "videos").string();
    rep.meta["ensemble"] = po.ensemble;
    po.blind = a.has("--blind");
    po.decode = decode;
    po.gripper_levels = levels;
    if (po.blind) ro.video_note = "[blind: not given to the policy]";
    auto factory = [&](const eval::PolicyRequest& r) -> std::unique_ptr<sim::Policy> {
      return std::make_unique<train::ModelPolicy>(run, r.task.instruction, po);
    };
    if (starts != "eval") {
      // The first recorded states of the split's episodes, matched to tasks by instruction, in split order.
      const auto infos = sim::tasks(suite);
      std::vector<int> want = ids;
      if (want.empty())
        for (const auto& t : infos) want.push_back(t.id);
      const auto& split = starts == "train" ? run.train_episodes : run.val_episodes;
      for (int id : want) {
        auto& v = ro.start_states[id];
        for (int64_t e : split) {
          const data::Episode& ep = episodes().at(e);
          if (ep.instruction != infos[id].instruction) continue;
          if (ep.sim_state_dim == 0 || ep.sim_states.empty())
            throw_error(cfg.data.path, ": episode ", e, " has no sim states (--starts ", starts,
                        " needs demos recorded with them, as rynn sim gen writes)");
          v.emplace_back(ep.sim_states.begin(), ep.sim_states.begin() + ep.sim_state_dim);
          if ((int)v.size() >= ro.trials) break;
        }
        if (v.empty())
          throw_error("rynn eval: --starts ", starts, ": no ", starts, " episode of ", cfg.data.path, " has task ", id,
                      "'s instruction \"", infos[id].instruction, "\"");
      }
      rep.meta["starts"] = starts + " episodes' first recorded states";
    }
    rep.rollout = ro;
    rep.suites.push_back(eval::evaluate_suite(suite, ids, factory, ro));
    for (const auto& t : rep.suites.back().tasks) std::fprintf(stderr, "%s\n", eval::task_line(suite, t).c_str());
  }
  if (!a.has("--policy-only") && cfg.eval.wm_episodes > 0) {
    const auto& eps = episodes();
    std::vector<eval::WmEpisode> wm;
    for (auto i : run.val_episodes.empty() ? std::vector<int64_t>{(int64_t)eps.size() - 1} : run.val_episodes) {
      const auto& e = eps.at(i);
      eval::WmEpisode w;
      w.name = "episode_" + std::to_string(i);
      size_t fs = (size_t)e.height * e.width * 3;
      int64_t T = std::min<int64_t>(e.length, cfg.eval.wm_steps + 1);
      for (int64_t t = 0; t < T; ++t) {
        std::vector<eval::RgbFrame> views{{e.height, e.width, {e.front.begin() + t * fs, e.front.begin() + (t + 1) * fs}}};
        if (cfg.sequence.wrist) views.push_back({e.height, e.width, {e.wrist.begin() + t * fs, e.wrist.begin() + (t + 1) * fs}});
        w.frames.push_back(views);
        w.actions.push_back(std::vector<float>(e.actions.begin() + t * e.action_dim, e.actions.begin() + (t + 1) * e.action_dim));
      }
      wm.push_back(std::move(w));
    }
    Predictor p(run);
    eval::WmEvalOptions wo;
    wo.horizon = (int)cfg.eval.wm_steps;
    wo.max_episodes = (int)cfg.eval.wm_episodes;
    wo.videos = (int)std::min<int64_t>(cfg.eval.videos, cfg.eval.wm_episodes);
    wo.video_dir = (fs::path(out) / "videos").string();
    wo.progress = true;
    set_num_threads(stage_threads);
    rep.wm = eval::evaluate_world_model(wm, p, &p, wo);
  }
  eval::write_report(out, rep);
  // The headline numbers at the top level of report.json.
  nlohmann::json j = eval::report_json(rep);
  if (!rep.suites.empty()) summary["success_rate"] = j.value("success_rate", 0.0);
  // report.json's top-level hz: the policy's actions/s, measured in the closed loop only (null without one).
  if (!rep.suites.empty()) summary["hz"] = j["hz"]["policy"];
  else j["hz"] = nullptr;
  if (rep.wm) {
    summary["psnr"] = rep.wm->vs_truth.psnr;
    summary["ssim"] = rep.wm->vs_truth.ssim;
    summary["lpips_proxy"] = rep.wm->vs_truth.lpips_proxy;
    summary["fvd_proxy"] = rep.wm->vs_truth.fvd_proxy ? nlohmann::json(*rep.wm->vs_truth.fvd_proxy) : nlohmann::json();
    summary["wm_frame_seconds"] = rep.wm->predict_s / std::max<int64_t>(1, rep.wm->vs_truth.frames);
  }
  for (auto& [k, v] : summary.items()) j[k] = v;
  eval::write_text_atomic((fs::path(out) / "report.json").string(), j.dump(2) + "\n");
  summary["report"] = (fs::path(out) / "report.md").string();
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

RYNN_COMMAND("eval", "evaluate a trained run: success rate, world-model metrics, Hz -> report.{json,md}",
             "usage: rynn eval RUN_DIR [--suite S] [--tasks 0,3] [--trials N] [--head continuous|discrete]\n"
             "                 [--wm-only | --policy-only] [--blind] [--replan n | --ensemble m] [--videos N] [--threads 2]\n"
             "                 [--open-loop 4]\n"
             "                 [--open-loop-stride 5] [--open-loop-until T] [--open-loop-dump FILE.jsonl]\n"
             "                 [--starts eval|train|val]\n"
             "                 [--decode auto|parallel|causal] [--gripper levels|binary]\n"
             "                 [--out DIR]\n"
             "Closed loop (LIBERO protocol): per task N trials from the fixed initial states, 10 wait steps, then\n"
             "the policy until success or the step limit; chunks execute open-loop (or re-plan every n steps).\n"
             "--ensemble m: ACT's temporal ensembling: a chunk every step (K times the model calls), each step's\n"
             "action the average of the chunks covering it, the oldest weighted most (exp(-m * age); ACT: 0.01),\n"
             "the gripper snapped after the average. Recorded as meta.ensemble (-1: off).\n"
             "--trials 0 skips the closed loop (an open-loop probe alone). --starts train|val starts the trials from\n"
             "the first recorded states of the run's training (or held-out) episodes instead of the evaluation states:\n"
             "the layouts it learnt from, against new ones (default eval).\n"
             "--decode: how a discrete head decodes its K action blocks. auto (default): as it was trained, all at once\n"
             "under the action mask, or block by block under the causal mask (sequence.action_mask: false); parallel /\n"
             "causal force one (a diagnosis: a model decoded under another mask than it learnt with).\n"
             "--gripper: a 7-D arm's gripper command snaps to the nearest value the training demos use when they use at\n"
             "most 8 (levels, default; rynn's experts: -1 open, 0 half open, +1 closed), else, or with binary, to LIBERO's\n"
             "-1 / +1 by sign (what rynn did before 2026-12-19). Recorded as meta.gripper_levels.\n"
             "World model: held-out episodes rolled out autoregressively with the true actions, compared with the\n"
             "truth and with the VQ reconstruction (PSNR, SSIM, lpips_proxy, fvd_proxy: proxies use a fixed filter\n"
             "bank, not published LPIPS/FVD). --blind blanks the instruction (the instruction-blind ablation).\n"
             "--videos N: rollout videos per task (world-model videos follow eval.videos); --threads: episodes in\n"
             "parallel (default 2); when given, also the cores of the open-loop probe and the world-model rollouts\n"
             "(else every core: pass --threads 1 beside other jobs). --open-loop N: action error of the predicted chunk against the recorded one on N\n"
             "held-out and N training episodes, each task in turn (every --open-loop-stride'th step, default " +
                 std::to_string(rynn::train::kOpenLoopStride) + "; normalised L1 per dim,\n"
             "gripper agreement after --gripper's snapping; 0: skip), in report.json under meta.open_loop, with\n"
             "the error of the training episodes' median trajectory on the same chunks (median_trajectory: the floor\n"
             "for a policy that sees nothing). --open-loop-until T compares only\n"
             "chunks that start before step T (where tasks sharing a scene differ by their instruction alone).\n"
             "--open-loop-dump FILE: every compared chunk as a JSON line {split, predictor (policy or\n"
             "median_trajectory), episode, t, pred, truth} (K x D raw actions).\n"
             "Writes report.json, report.md, plots/ and videos/ into RUN_DIR (or --out).",
             run);

}  // namespace
