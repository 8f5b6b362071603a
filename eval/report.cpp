#include "eval/report.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/check.h"
#include "eval/plots.h"

namespace rynn::eval {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json step_or_null(int s) { return s < 0 ? json(nullptr) : json(s); }  // a step, or never (-1)

std::string pct(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100 * v);
  return b;
}
std::string num(double v, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string ci(const Interval& i) { return "[" + pct(i.lo) + ", " + pct(i.hi) + "]"; }

std::string md_escape(std::string s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

const char* kFeatureNote =
    "lpips_proxy and fvd_proxy use the fixed hand-designed filter bank of eval/features.h (colour-opponent "
    "channels + Gabor pyramid, 3 scales, no learned weights) in place of AlexNet/VGG and I3D; they are not "
    "comparable with published LPIPS / FVD.";

// Mean of per-task rates over every evaluated task, pooled Hz.
struct Overall {
  double success_rate = 0, hz_policy = 0, hz_total = 0;
  int tasks = 0;
};
Overall overall(const EvalReport& r) {
  Overall o;
  std::vector<EpisodeResult> all;
  for (const auto& s : r.suites)
    for (const auto& t : s.tasks) {
      o.success_rate += t.stats.success_rate;
      ++o.tasks;
      all.insert(all.end(), t.episodes.begin(), t.episodes.end());
    }
  if (o.tasks) o.success_rate /= o.tasks;
  const SuccessStats p = summarize(all);
  o.hz_policy = p.hz_policy;
  o.hz_total = p.hz_total;
  return o;
}

}  // namespace

void write_text_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw_error(path, ": cannot open for writing");
    f << text;
    f.flush();
    if (!f) throw_error(path, ": write failed");
  }
  fs::rename(tmp, path);
}

json success_json(const SuccessStats& s) {
  return {{"success_rate", s.success_rate},
          {"successes", s.successes},
          {"trials", s.trials},
          {"ci95", {s.ci95.lo, s.ci95.hi}},
          {"mean_length", s.mean_length},
          {"diverged", s.diverged},
          {"reached", s.reached},
          {"lifted", s.lifted},
          {"wrong_first", s.wrong_first},
          {"goals_met", s.goals_met},
          {"goals", s.goals},
          {"hz", {{"policy", s.hz_policy}, {"total", s.hz_total}}}};
}

json progress_json(const sim::Progress& p) {
  json goals = json::array();
  for (const auto& g : p.goals) {
    json jg = {{"target", g.target}, {"reach_m", finite_or_null(g.reach_m)}, {"met", g.met},
               {"reached_step", step_or_null(g.reached_step)}, {"met_step", step_or_null(g.met_step)}};
    if (g.pick) {
      jg["lift_m"] = g.lift_m;
      jg["lifted_step"] = step_or_null(g.lifted_step);
      jg["close_m"] = finite_or_null(g.close_m);
      jg["close_offset"] = std::isfinite(g.close_m) ? json(g.close_offset) : json(nullptr);
    }
    goals.push_back(jg);
  }
  return {{"stage", p.stage()},
          {"goals_met", p.goals_met()},
          {"first_moved", p.first_moved.empty() ? json(nullptr) : json(p.first_moved)},
          {"wrong_first", p.wrong_first()},
          {"distractor_moved", p.distractor_moved.empty() ? json(nullptr) : json(p.distractor_moved)},
          {"goals", goals}};
}

std::string task_line(const std::string& suite, const TaskResult& t) {
  char b[512];
  std::snprintf(b, sizeof b, "%s task %d %s: %d/%d (%.0f%%); reached %d, lifted %d, wrong object first %d", suite.c_str(),
                t.info.id, t.info.name.c_str(), t.stats.successes, t.stats.trials, 100 * t.stats.success_rate,
                t.stats.reached, t.stats.lifted, t.stats.wrong_first);
  std::string line = b;
  if (t.stats.goals > t.stats.trials)  // several goals a trial: how many were met
    line += ", goals met " + std::to_string(t.stats.goals_met) + "/" + std::to_string(t.stats.goals);
  return line;
}

json wm_metrics_json(const WmMetrics& m) {
  return {{"psnr", m.psnr},
          {"ssim", m.ssim},
          {"lpips_proxy", m.lpips_proxy},
          {"fvd_proxy", m.fvd_proxy ? finite_or_null(*m.fvd_proxy) : json(nullptr)},
          {"frames", m.frames},
          {"psnr_per_step", m.psnr_per_step},
          {"ssim_per_step", m.ssim_per_step}};
}

json report_json(const EvalReport& r) {
  json j;
  j["run"] = r.run;
  j["meta"] = r.meta;
  const Overall o = overall(r);
  j["success_rate"] = o.tasks ? json(o.success_rate) : json(nullptr);
  // Hz is measured only in the closed loop; without one (--trials 0, --wm-only) it is null, not 0.
  j["hz"] = o.tasks ? json{{"policy", o.hz_policy}, {"total", o.hz_total}}
                    : json{{"policy", nullptr}, {"total", nullptr}};
  if (!r.suites.empty())  // (no closed loop, no protocol: --wm-only, --trials 0)
    j["protocol"] = {{"trials", r.rollout.trials},
                     {"first_init", r.rollout.first_init},
                     {"wait_steps", r.rollout.wait_steps},
                     {"res", r.rollout.res},
                     {"starts", r.rollout.start_states.empty() ? "evaluation states" : "recorded states"},
                     {"ci", "95% Wilson score interval"}};
  json suites = json::object();
  for (const auto& s : r.suites) {
    json js;
    js["success_rate"] = s.mean_task_success;
    js["pooled"] = success_json(s.stats);
    js["ci95"] = {s.stats.ci95.lo, s.stats.ci95.hi};
    js["hz"] = {{"policy", s.stats.hz_policy}, {"total", s.stats.hz_total}};
    js["wall_s"] = s.wall_s;
    json tasks = json::array();
    for (const auto& t : s.tasks) {
      json jt = success_json(t.stats);
      jt["id"] = t.info.id;
      jt["name"] = t.info.name;
      jt["instruction"] = t.info.instruction;
      jt["max_steps"] = t.info.max_steps;
      if (!t.setting.empty()) jt["setting"] = t.setting;
      json eps = json::array(), vids = json::array();
      for (const auto& e : t.episodes) {
        eps.push_back({{"init", e.init_index}, {"success", e.success}, {"diverged", e.diverged}, {"length", e.length},
                       {"progress", progress_json(e.progress)}});
        if (!e.video.empty()) vids.push_back(e.video);
      }
      jt["episodes"] = eps;
      jt["videos"] = vids;
      tasks.push_back(jt);
    }
    js["tasks"] = tasks;
    json settings = json::object();
    for (const auto& st : s.settings) settings[st.setting] = success_json(st.stats);
    js["settings"] = settings;
    suites[s.suite] = js;
  }
  j["suites"] = suites;
  if (r.wm) {
    const WmResult& w = *r.wm;
    json jw = wm_metrics_json(w.vs_truth);
    jw["episodes"] = w.episodes;
    jw["horizon"] = w.horizon;
    jw["views"] = w.views;
    jw["predict_s"] = w.predict_s;
    jw["vs_reference"] = w.vs_reference ? wm_metrics_json(*w.vs_reference) : json(nullptr);
    jw["reference_vs_truth"] = w.reference_vs_truth ? wm_metrics_json(*w.reference_vs_truth) : json(nullptr);
    jw["feature_network"] = kFeatureNote;
    jw["videos"] = w.videos;
    j["wm"] = jw;
  }
  return j;
}

std::string report_markdown(const EvalReport& r) {
  std::ostringstream md;
  md << "# Evaluation report" << (r.run.empty() ? "" : ": " + r.run) << "\n\n";
  if (!r.suites.empty()) {
    md << "## Closed-loop success\n\n"
       << "Protocol: " << r.rollout.trials << " trials per task from "
       << (r.rollout.start_states.empty()
               ? "fixed initial states " + std::to_string(r.rollout.first_init) + ".." +
                     std::to_string(r.rollout.first_init + r.rollout.trials - 1)
               : std::string("recorded start states (not the evaluation states; see meta.starts)"))
       << ", " << r.rollout.wait_steps
       << " wait steps, images " << r.rollout.res << " px. Success in %, 95% Wilson interval.\n\n";
    md << "| suite | success (mean of tasks) | pooled 95% CI | trials | mean length | diverged | Hz (policy) | Hz (loop) |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : r.suites)
      md << "| " << s.suite << " | " << pct(s.mean_task_success) << " | " << ci(s.stats.ci95) << " | " << s.stats.trials
         << " | " << num(s.stats.mean_length, "%.1f") << " | " << s.stats.diverged << " | "
         << num(s.stats.hz_policy, "%.1f") << " | " << num(s.stats.hz_total, "%.1f") << " |\n";
    const Overall o = overall(r);
    if (r.suites.size() > 1)
      md << "| **average** | " << pct(o.success_rate) << " | | | | | " << num(o.hz_policy, "%.1f") << " | "
         << num(o.hz_total, "%.1f") << " |\n";
    md << "\n";
    for (const auto& s : r.suites) {
      md << "### " << s.suite << "\n\n![success](plots/success_" << s.suite << ".png)\n\n";
      md << "| task | instruction | setting | success | 95% CI | trials | mean length | diverged | reached | lifted "
            "| wrong object first |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& t : s.tasks)
        md << "| " << t.info.id << " " << md_escape(t.info.name) << " | " << md_escape(t.info.instruction) << " | "
           << (t.setting.empty() ? "-" : t.setting) << " | " << pct(t.stats.success_rate) << " | " << ci(t.stats.ci95)
           << " | " << t.stats.trials << " | " << num(t.stats.mean_length, "%.1f") << " | " << t.stats.diverged
           << " | " << t.stats.reached << " | " << t.stats.lifted << " | " << t.stats.wrong_first << " |\n";
      md << "\nreached: the grip site came within " << num(100 * sim::kReachedM, "%.0f")
         << " cm of the first unmet goal's object (or handle, button), or a goal holds; lifted: that object rose "
         << num(100 * sim::kLiftedM, "%.0f") << " cm above its start, or a pick goal holds (an episode whose goals all hold counts as both); wrong "
         << "object first: the first object to move " << num(100 * sim::kMovedM, "%.0f")
         << " cm is none the goals name. Counts of trials.\n";
      if (!s.settings.empty()) {
        md << "\n| setting | success | 95% CI | trials |\n|---|---|---|---|\n";
        for (const auto& st : s.settings)
          md << "| " << st.setting << " | " << pct(st.stats.success_rate) << " | " << ci(st.stats.ci95) << " | "
             << st.stats.trials << " |\n";
      }
      md << "\n";
    }
  }
  if (r.wm) {
    const WmResult& w = *r.wm;
    md << "## World model\n\n"
       << w.episodes << " held-out episodes, " << w.horizon << "-step autoregressive rollouts with ground-truth "
       << "actions, " << w.views << " view(s). PSNR in dB (range 1), SSIM and lpips_proxy x100.\n\n"
       << "| comparison | PSNR | SSIM | lpips_proxy | fvd_proxy | frames |\n|---|---|---|---|---|---|\n";
    auto row = [&](const std::string& name, const WmMetrics& m) {
      md << "| " << name << " | " << num(m.psnr, "%.2f") << " | " << num(100 * m.ssim, "%.2f") << " | "
         << num(100 * m.lpips_proxy, "%.2f") << " | " << (m.fvd_proxy ? num(*m.fvd_proxy, "%.4g") : "n/a") << " | "
         << m.frames << " |\n";
    };
    row("model vs truth", w.vs_truth);
    if (w.vs_reference) row("model vs reference", *w.vs_reference);
    if (w.reference_vs_truth) row("reference vs truth", *w.reference_vs_truth);
    md << "\n" << kFeatureNote << "\n\n";
    if (!w.vs_truth.psnr_per_step.empty()) {
      md << "PSNR per rollout step: ";
      for (size_t t = 0; t < w.vs_truth.psnr_per_step.size(); ++t)
        md << (t ? ", " : "") << num(w.vs_truth.psnr_per_step[t], "%.2f");
      md << "\n\n";
    }
    md << "![psnr](plots/wm_psnr.png) ![ssim](plots/wm_ssim.png)\n\n";
  }
  if (r.meta.contains("open_loop") && r.meta["open_loop"].is_object() && !r.meta["open_loop"].empty()) {
    // Written by rynn eval (train::open_loop_json):
    // {"val"|"train": {stride, chunks, l1, l1_first, l1_per_dim, gripper_agree,
    //                  median_trajectory: {l1, l1_first, l1_per_dim}}}; each split's floor gets a row of its own.
    // Every split is compared at the same stride.
    const int64_t stride = r.meta["open_loop"].begin()->value("stride", (int64_t)0);
    md << "## Open-loop actions\n\nThe predicted chunk from recorded observations against the recorded chunk, "
       << "every " << stride << "th step; mean |error| in normalised [-1, 1] units. The median trajectory of the "
       << "training episodes, blind to every observation, is the floor a policy must beat.\n\n"
       << "| episodes | chunks | L1 (all) | L1 (first action) | L1 per dim | gripper agrees | median trajectory L1 |\n"
       << "|---|---|---|---|---|---|---|\n";
    auto dims = [&](const nlohmann::json& v) {
      std::string s;
      for (const auto& d : v.value("l1_per_dim", nlohmann::json::array())) s += (s.empty() ? "" : " ") + num(d.get<double>(), "%.3f");
      return s;
    };
    for (auto& [name, v] : r.meta["open_loop"].items()) {
      md << "| " << name << " | " << v.value("chunks", 0) << " | " << num(v.value("l1", 0.0), "%.4f") << " | "
         << num(v.value("l1_first", 0.0), "%.4f") << " | " << dims(v) << " | " << num(100 * v.value("gripper_agree", 0.0), "%.1f")
         << "% | " << (v.contains("median_trajectory") ? num(v["median_trajectory"].value("l1", 0.0), "%.4f") : std::string("-")) << " |\n";
    }
    for (auto& [name, v] : r.meta["open_loop"].items())
      if (v.contains("median_trajectory")) {
        const auto& m = v["median_trajectory"];
        md << "| " << name << ", median trajectory | " << v.value("chunks", 0) << " | " << num(m.value("l1", 0.0), "%.4f")
           << " | " << num(m.value("l1_first", 0.0), "%.4f") << " | " << dims(m) << " | | |\n";
      }
    md << "\n";
  }
  if (!r.meta.empty()) md << "## Run\n\n```json\n" << r.meta.dump(2) << "\n```\n";
  return md.str();
}

void write_report(const std::string& run_dir, const EvalReport& r) {
  fs::create_directories(fs::path(run_dir) / "plots");
  const std::string plots = (fs::path(run_dir) / "plots").string();
  std::vector<Bar> suite_bars;
  for (const auto& s : r.suites) {
    std::vector<Bar> bars;
    for (const auto& t : s.tasks) bars.push_back({"T" + std::to_string(t.info.id), t.stats.success_rate, t.stats.ci95.lo, t.stats.ci95.hi});
    write_bar_chart(plots + "/success_" + s.suite + ".png", bars,
                    {s.suite + ": success per task (95% CI)", "success", 1.0, 0, 360, true});
    suite_bars.push_back({s.suite, s.mean_task_success, s.stats.ci95.lo, s.stats.ci95.hi});
  }
  if (!suite_bars.empty())
    write_bar_chart(plots + "/success_suites.png", suite_bars, {"success per suite (95% CI, pooled)", "success", 1.0, 0, 360, true});
  if (r.wm) {
    const WmResult& w = *r.wm;
    struct Cmp {
      std::string label;
      const WmMetrics* m;
    };
    std::vector<Cmp> cmps = {{"model-truth", &w.vs_truth}};
    if (w.vs_reference) cmps.push_back({"model-ref", &*w.vs_reference});
    if (w.reference_vs_truth) cmps.push_back({"ref-truth", &*w.reference_vs_truth});
    auto chart = [&](const std::string& name, const std::string& title, auto get, double ymax) {
      std::vector<Bar> bars;
      for (const auto& c : cmps) bars.push_back({c.label, get(*c.m), std::nullopt, std::nullopt});
      write_bar_chart(plots + "/wm_" + name + ".png", bars, {title, name, ymax, 0, 360, false});
    };
    chart("psnr", "world model: PSNR (dB)", [](const WmMetrics& m) { return m.psnr; }, 0.0);
    chart("ssim", "world model: SSIM", [](const WmMetrics& m) { return m.ssim; }, 1.0);
    chart("lpips_proxy", "world model: lpips_proxy (lower is better)", [](const WmMetrics& m) { return m.lpips_proxy; }, 0.0);
    chart("fvd_proxy", "world model: fvd_proxy (lower is better)",
          [](const WmMetrics& m) { return m.fvd_proxy ? *m.fvd_proxy : NAN; }, 0.0);
  }
  write_text_atomic((fs::path(run_dir) / "report.json").string(), report_json(r).dump(2) + "\n");
  write_text_atomic((fs::path(run_dir) / "report.md").string(), report_markdown(r));
}

}  // namespace rynn::eval
