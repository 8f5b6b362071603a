#pragma once
// Evaluation reports in a run directory:
//   report.json  every number (closed-loop results per suite / task / SO100 setting, Hz, WM metrics)
//   report.md    tables like the paper's (per-task success with 95% CI, suite averages, WM metrics, Hz)
//   plots/       success_<suite>.png (per task, CI whiskers), success_suites.png, wm_<metric>.png
// Every file is written to a temporary name and renamed, so an interrupted write leaves the old report.
// Videos are written by the harnesses (rollout_eval, wm_eval) into <run>/videos/; the report links them.
//
// report.json keys: "success_rate" (mean of per-task rates over all evaluated tasks), "hz" {"policy",
// "total"}, "suites" {suite: {"success_rate" (mean of its tasks), "pooled" {...}, "tasks" [...],
// "settings" {...}}}; each task also counts "reached", "lifted" and "wrong_first" trials, and each of its
// "episodes" has a "progress" {"stage", "goals_met", "first_moved", "wrong_first", "distractor_moved", "goals" [{"target",
// "reach_m", "lift_m", "close_m", "close_offset", "met", "reached_step", "lifted_step", "met_step"}]} (sim/progress.h); "wm" {"psnr", "ssim", "lpips_proxy", "fvd_proxy", ... , "vs_reference",
// "reference_vs_truth"}, "meta" (whatever the caller passes: head, chunk size, checkpoint).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eval/rollout_eval.h"
#include "eval/wm_eval.h"

namespace rynn::eval {

struct EvalReport {
  std::string run;          // shown in the title
  nlohmann::json meta = nlohmann::json::object();
  RolloutEvalOptions rollout;  // protocol settings used (trials, wait steps, res)
  std::vector<SuiteResult> suites;
  std::optional<WmResult> wm;
};

nlohmann::json success_json(const SuccessStats& s);
nlohmann::json progress_json(const sim::Progress& p);
// One line per task for the terminal: "goal task 2 bowl_on_plate: 3/10 (30%); reached 9, lifted 5, wrong object first 1".
std::string task_line(const std::string& suite, const TaskResult& t);
nlohmann::json wm_metrics_json(const WmMetrics& m);
nlohmann::json report_json(const EvalReport& r);
std::string report_markdown(const EvalReport& r);

// Writes report.json, report.md and plots/ under run_dir (created when missing).
void write_report(const std::string& run_dir, const EvalReport& r);

// Writes `text` to path.tmp and renames it over path.
void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace rynn::eval
