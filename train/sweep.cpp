#include "train/sweep.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/check.h"
#include "core/text_file.h"
#include "core/safetensors.h"
#include "train/checkpoint.h"
#include "train/dataset.h"
#include "train/trainer.h"

namespace rynn::train {

namespace fs = std::filesystem;

namespace {

int line_of(const YAML::Node& n) { return n.Mark().line + 1; }

// A YAML value as override text: scalars as written, lists in flow style ("[0, 1]").
std::string value_text(const YAML::Node& n, const std::string& where) {
  if (n.IsScalar() && n.Tag() == "!") {  // quoted in the file ("", "true"): stays a string
    YAML::Emitter e;
    e << YAML::DoubleQuoted << n.Scalar();
    return e.c_str();
  }
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) {
    YAML::Emitter e;
    e << YAML::Flow << n;
    return e.c_str();
  }
  throw_error(where, ": expected a value (a scalar or a list)");
}

// overrides: {train: {wm_ratio: 0}} and {train.wm_ratio: 0} both give ("train.wm_ratio", "0").
void flatten(const YAML::Node& n, const std::string& prefix, const std::string& where, std::vector<Override>& out) {
  if (!n.IsMap()) throw_error(where, ": overrides: must be a map of key: value");
  for (auto it = n.begin(); it != n.end(); ++it) {
    std::string k = (prefix.empty() ? "" : prefix + ".") + it->first.as<std::string>();
    if (it->second.IsMap())
      flatten(it->second, k, where, out);
    else
      out.push_back({k, value_text(it->second, where + ": " + k)});
  }
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum((unsigned char)c) || c == '.' || c == '_' || c == '-' || c == '=' || c == '+') ? c : '_';
  return o;
}

std::string leaf(const std::string& key) {
  auto d = key.rfind('.');
  return d == std::string::npos ? key : key.substr(d + 1);
}

// "<sweep>-chunk=2-wrist=false": the last part of each key, the full key where two keys share a last part.
std::string run_name(const std::string& sweep, const std::vector<Override>& own, const std::vector<std::string>& keys) {
  std::map<std::string, int> leaves;
  for (auto& k : keys) leaves[leaf(k)]++;
  std::string n = sweep;
  for (auto& [k, v] : own) n += "-" + sanitize((leaves[leaf(k)] > 1 ? k : leaf(k)) + "=" + v);
  return own.empty() ? n + "-base" : n;
}

// The resolved config with the fields a sweep may change without retraining blanked, as YAML text.
std::string training_identity(RunConfig c) {
  c.eval.trials = 0;
  return to_yaml(c);
}

std::string first_difference(const std::string& a, const std::string& b) {
  std::stringstream sa(a), sb(b);
  std::string la, lb, section;
  while (true) {
    bool ga = (bool)std::getline(sa, la), gb = (bool)std::getline(sb, lb);
    if (!ga && !gb) return "";
    if (!la.empty() && la[0] != ' ') section = la;
    if (la != lb) return section + " '" + (ga ? la : "") + "' vs '" + (gb ? lb : "") + "'";
  }
}

int64_t checkpoint_step(const std::string& dir) {
  std::string n = fs::path(dir).filename().string();
  try {
    return n.rfind("step_", 0) == 0 ? std::stoll(n.substr(5)) : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

// Value of a dotted key in the resolved config.
// `resolved` is YAML::Load(to_yaml(cfg)) of the run's config.
std::string resolved_value(const YAML::Node& resolved, const std::string& key) {
  YAML::Node n = YAML::Clone(resolved);  // `n = n[p]` below assigns into the node it holds: walk a copy
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (!n.IsMap() || !n[p]) return "";
    n = n[p];
  }
  if (n.IsScalar()) return n.Scalar();  // discrete, not the emitter's "discrete"
  return n.IsSequence() ? value_text(n, key) : "";
}

void log_line(const SweepOptions& opt, const std::string& s) {
  if (!opt.quiet) std::fprintf(stderr, "%s\n", s.c_str());
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& cli) {
  SweepSpec s;
  s.file = path;
  std::ifstream in(path);
  if (!in) throw_error(path, ": cannot open sweep file");
  YAML::Node root;
  try {
    root = YAML::Load(read_text_file(path));
  } catch (const YAML::Exception& e) {
    throw_error(path, ":", e.mark.line + 1, ": YAML syntax error: ", e.msg);
  }
  if (!root.IsMap()) throw_error(path, ": a sweep file is a map (base, name, out_dir, overrides, grid | runs)");
  const std::set<std::string> known{"base", "name", "out_dir", "overrides", "grid", "runs"};
  for (auto it = root.begin(); it != root.end(); ++it)
    if (!known.count(it->first.as<std::string>()))
      throw_error(path, ":", line_of(it->first), ": unknown key ", it->first.as<std::string>(),
                  " (known here: base, name, out_dir, overrides, grid, runs)");
  auto scalar = [&](const char* k) -> std::string {
    if (!root[k]) return "";
    if (!root[k].IsScalar()) throw_error(path, ":", line_of(root[k]), ": ", k, ": expected a string");
    return root[k].Scalar();
  };
  // The sweep's own fields, then the command line.
  if (!root["base"]) throw_error(path, ": base: missing (the run config the sweep varies)");
  fs::path base = scalar("base");
  if (base.is_relative()) base = fs::path(path).parent_path() / base;
  s.base = base.lexically_normal().string();
  if (!fs::exists(s.base)) throw_error(path, ":", line_of(root["base"]), ": base: cannot open ", s.base);
  s.name = root["name"] ? scalar("name") : fs::path(path).stem().string();
  s.out_dir = scalar("out_dir");
  std::vector<Override> common;
  if (root["overrides"]) flatten(root["overrides"], "", path + ":" + std::to_string(line_of(root["overrides"])), common);
  for (auto& a : cli) {
    auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) throw_error("command line: override '", a, "' must look like key.sub=value");
    std::string k = a.substr(0, eq), v = a.substr(eq + 1);
    if (k == "name") s.name = v;
    else if (k == "out_dir") s.out_dir = v;
    else common.push_back({k, v});
  }
  if (s.name.empty() || sanitize(s.name) != s.name)
    throw_error(path, ": name: '", s.name, "' must be non-empty letters, digits, '.', '_', '-'");
  std::vector<std::string> common_args;
  for (auto& [k, v] : common) common_args.push_back(k + "=" + v);
  RunConfig base_cfg;
  try {
    base_cfg = load_run_config(s.base, common_args);
  } catch (const Error& e) {
    throw_error(path, ": base + overrides: ", e.what());
  }
  if (s.out_dir.empty()) s.out_dir = base_cfg.out_dir;
  s.dir = (fs::path(s.out_dir) / s.name).string();

  // The points: a grid or a list.
  if (root["grid"] && root["runs"])
    throw_error(path, ":", line_of(root["runs"]), ": give either grid: or runs:, not both");
  if (!root["grid"] && !root["runs"]) throw_error(path, ": no grid: or runs: (nothing to sweep)");
  struct Point {
    std::string name;
    std::vector<Override> own;
    int line;                        // the runs: entry, or the grid: key
    std::map<std::string, int> key_line;  // grid: the line of each key
  };
  std::vector<Point> points;
  if (root["grid"]) {
    const YAML::Node& g = root["grid"];
    int gl = line_of(g);
    for (auto it = root.begin(); it != root.end(); ++it)
      if (it->first.as<std::string>() == "grid") gl = line_of(it->first);
    if (!g.IsMap() || g.size() == 0)
      throw_error(path, ":", gl, ": grid: is empty (map each key to a list of values, e.g. train.wm_ratio: [0, 0.5])");
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    std::map<std::string, int> key_line;
    for (auto it = g.begin(); it != g.end(); ++it) {
      std::string k = it->first.as<std::string>();
      key_line[k] = line_of(it->first);
      std::string where = path + ":" + std::to_string(line_of(it->first)) + ": grid: " + k;
      if (!it->second.IsSequence()) throw_error(where, ": expected a list of values, e.g. [a, b]");
      if (it->second.size() == 0) throw_error(where, ": empty list of values");
      std::vector<std::string> vals;
      // A named copy: it->second lives in a proxy that dies before a range-for's body runs.
      const YAML::Node list = it->second;
      for (const auto& v : list) vals.push_back(value_text(v, where));
      axes.push_back({k, vals});
      s.keys.push_back(k);
    }
    // Cartesian product, the first key outermost.
    std::vector<size_t> idx(axes.size(), 0);
    while (true) {
      Point p{"", {}, gl, key_line};
      for (size_t a = 0; a < axes.size(); ++a) p.own.push_back({axes[a].first, axes[a].second[idx[a]]});
      points.push_back(p);
      size_t a = axes.size();
      while (a > 0 && ++idx[a - 1] == axes[a - 1].second.size()) idx[--a] = 0;
      if (a == 0) break;
    }
  } else {
    const YAML::Node& r = root["runs"];
    if (!r.IsSequence() || r.size() == 0)
      throw_error(path, ":", line_of(r), ": runs: is empty (a list of {name: ..., overrides: {key: value}})");
    for (const auto& e : r) {
      std::string where = path + ":" + std::to_string(line_of(e)) + ": runs";
      if (!e.IsMap()) throw_error(where, ": each entry is a map {name: ..., overrides: {...}}");
      Point p{"", {}, line_of(e), {}};
      for (auto it = e.begin(); it != e.end(); ++it) {
        std::string k = it->first.as<std::string>();
        if (k == "name") p.name = value_text(it->second, where + ": name");
        else if (k == "overrides") flatten(it->second, "", where, p.own);
        else throw_error(where, ": unknown key ", k, " (known here: name, overrides)");
      }
      if (!p.name.empty() && sanitize(p.name) != p.name)
        throw_error(where, ": name: '", p.name, "' must be letters, digits, '.', '_', '-', '='");
      for (auto& [k, v] : p.own)
        if (std::find(s.keys.begin(), s.keys.end(), k) == s.keys.end()) s.keys.push_back(k);
      points.push_back(p);
    }
  }
  for (auto& [k, v] : common)
    if (std::find(s.keys.begin(), s.keys.end(), k) != s.keys.end())
      throw_error(path, ": ", k, " is set for every run (overrides: or the command line) and also varied by the sweep");

  // Resolve every run now: a bad key or value stops the sweep before any work.
  std::set<std::string> names;
  for (auto& p : points) {
    SweepRun run;
    run.own = p.own;
    run.name = p.name.empty() ? run_name(s.name, p.own, s.keys) : s.name + "-" + p.name;
    run.dir = (fs::path(s.dir) / run.name).string();
    if (!names.insert(run.name).second)
      throw_error(path, ":", p.line, ": two runs are named ", run.name, " (give the runs distinct names or values)");
    run.config_args = common_args;
    for (auto& [k, v] : p.own) run.config_args.push_back(k + "=" + v);
    run.config_args.push_back("name=" + run.name);
    run.config_args.push_back("out_dir=" + s.dir);
    try {
      run.cfg = load_run_config(s.base, run.config_args);
    } catch (const Error& e) {
      // Name the sweep file's line of the key at fault, and the override as the sweep file wrote it.
      std::string msg = e.what();
      int line = p.line;
      for (auto& a : run.config_args) {
        auto at = msg.find("command line " + a);
        if (at == std::string::npos) continue;
        msg.erase(at, std::string("command line ").size());
        auto kl = p.key_line.find(a.substr(0, a.find('=')));
        if (kl != p.key_line.end()) line = kl->second;
        break;
      }
      throw_error(path, ":", line, ": run ", run.name, ": ", msg);
    }
    s.runs.push_back(std::move(run));
  }
  return s;
}

RunState inspect_run(const SweepRun& run) {
  RunState st;
  auto ck = latest_checkpoint(run.dir);
  if (!ck) return st;
  st.step = checkpoint_step(*ck);
  fs::path saved = fs::path(run.dir) / "config.yaml";
  try {
    RunConfig old = parse_run_config(read_text_file(saved.string()), saved.string());
    std::string d = first_difference(training_identity(old), training_identity(run.cfg));
    if (!d.empty()) st.mismatch = saved.string() + " is another config (" + d + "); remove the directory to rerun it";
  } catch (const Error& e) {
    st.mismatch = std::string("cannot read the run's config: ") + e.what();
  }
  st.trained = st.mismatch.empty() && st.step == run.cfg.train.steps;
  RunRecord r = read_record(run.dir);
  st.evaluated = st.trained && r.eval == "ok" && r.eval_step == st.step && r.eval_trials == run.cfg.eval.trials &&
                 fs::exists(fs::path(run.dir) / "report.json");
  return st;
}

RunRecord read_record(const std::string& run_dir) {
  RunRecord r;
  fs::path p = fs::path(run_dir) / "sweep.json";
  if (!fs::exists(p)) return r;
  try {
    auto j = nlohmann::json::parse(read_text_file(p.string()));
    r.train = j.value("train", "");
    r.eval = j.value("eval", "");
    r.message = j.value("message", "");
    r.train_s = j.value("train_s", -1.0);
    r.eval_s = j.value("eval_s", -1.0);
    r.eval_step = j.value("eval_step", (int64_t)-1);
    r.eval_trials = j.value("eval_trials", (int64_t)-1);
  } catch (const std::exception&) {
    return RunRecord{};  // a torn or foreign file: as if the sweep had done nothing here
  }
  return r;
}

void write_record(const std::string& run_dir, const RunRecord& r) {
  fs::create_directories(run_dir);
  nlohmann::json j{{"train", r.train},   {"eval", r.eval},           {"message", r.message},
                   {"train_s", r.train_s}, {"eval_s", r.eval_s},     {"eval_step", r.eval_step},
                   {"eval_trials", r.eval_trials}};
  write_file_atomic((fs::path(run_dir) / "sweep.json").string(), j.dump(2) + "\n");
}

std::vector<RunOutcome> run_sweep(const SweepSpec& spec, const std::vector<size_t>& which, const SweepHooks& hooks,
                                  const SweepOptions& opt) {
  using clock = std::chrono::steady_clock;
  auto call = [](const std::function<StepResult()>& f) -> StepResult {
    try {
      return f();
    } catch (const std::exception& e) {
      return {false, e.what()};
    }
  };
  std::vector<RunOutcome> out;
  auto finished = [&](const RunOutcome& o) {  // every way out of a run: record it, rewrite the tables
    out.push_back(o);
    if (opt.tables) write_sweep_tables(spec);
  };
  for (size_t i = 0; i < which.size(); ++i) {
    const SweepRun& run = spec.runs.at(which[i]);
    const std::string tag = "[" + opt.label + " " + std::to_string(i + 1) + "/" + std::to_string(which.size()) + "] " + run.name;
    RunOutcome o{run.name, "-", "-"};
    RunState st = inspect_run(run);
    if (!st.mismatch.empty()) {
      log_line(opt, tag + ": not run: " + st.mismatch);
      o.train = "stale";
      finished(o);
      continue;
    }
    RunRecord rec = read_record(run.dir);
    if (st.trained) {
      o.train = "skipped";
    } else {
      const bool resume = st.step > 0;
      log_line(opt, tag + (resume ? ": resuming at step " + std::to_string(st.step) : ": training") + " (" +
                        std::to_string(run.cfg.train.steps) + " steps, log " + run.dir + "/train.log)");
      fs::create_directories(run.dir);
      auto t0 = clock::now();
      StepResult r = call([&] { return hooks.train(run, resume); });
      double dt = std::chrono::duration<double>(clock::now() - t0).count();
      if (r.ok) {
        st = inspect_run(run);
        if (!st.trained) r = {false, "training ended at step " + std::to_string(st.step) + " of " + std::to_string(run.cfg.train.steps)};
      }
      if (!r.ok) {
        rec.train = "failed";
        rec.message = "train: " + r.message;
        write_record(run.dir, rec);
        log_line(opt, tag + ": FAILED: " + rec.message);
        o.train = "failed";
        finished(o);
        continue;
      }
      rec = RunRecord{};
      rec.train = "ok";
      rec.train_s = dt;
      write_record(run.dir, rec);
      o.train = resume ? "resumed" : "trained";
      log_line(opt, tag + ": trained in " + fmt("%.1f", dt) + " s");
    }
    if (!opt.eval) {
      o.eval = "off";
    } else if (st.evaluated) {
      o.eval = "skipped";
    } else {
      log_line(opt, tag + ": evaluating (" + std::to_string(run.cfg.eval.trials) + " trials a task, log " + run.dir +
                        "/eval.log)");
      auto t0 = clock::now();
      StepResult r = call([&] { return hooks.eval(run); });
      double dt = std::chrono::duration<double>(clock::now() - t0).count();
      if (r.ok && !fs::exists(fs::path(run.dir) / "report.json")) r = {false, "no report.json was written"};
      if (r.ok) {
        rec.eval = "ok";
        rec.eval_s = dt;
        rec.eval_step = st.step;
        rec.eval_trials = run.cfg.eval.trials;
        rec.message = "";
        o.eval = "evaluated";
        log_line(opt, tag + ": evaluated in " + fmt("%.1f", dt) + " s");
      } else {
        rec.eval = "failed";
        rec.message = "eval: " + r.message;
        o.eval = "failed";
        log_line(opt, tag + ": FAILED: " + rec.message);
      }
      write_record(run.dir, rec);
    }
    if (o.train == "skipped" && (o.eval == "skipped" || o.eval == "off"))
      log_line(opt, tag + ": skipped (finished at step " + std::to_string(st.step) +
                        (o.eval == "skipped" ? ", evaluated)" : ")"));
    finished(o);
  }
  return out;
}

std::vector<size_t> select_runs(const SweepSpec& spec, const std::string& names) {
  std::string known;
  for (auto& r : spec.runs) known += (known.empty() ? "" : ", ") + r.name;
  std::set<size_t> picked;
  std::stringstream ss(names);
  for (std::string n; std::getline(ss, n, ',');) {
    if (n.empty()) continue;
    size_t i = 0;
    while (i < spec.runs.size() && spec.runs[i].name != n && spec.runs[i].name != spec.name + "-" + n) ++i;
    if (i == spec.runs.size()) throw_error(spec.file, ": --only: no run named ", n, " (runs: ", known, ")");
    if (!picked.insert(i).second) throw_error(spec.file, ": --only: ", n, " is named twice");
  }
  if (picked.empty()) throw_error(spec.file, ": --only: no run named (runs: ", known, ")");
  return {picked.begin(), picked.end()};
}

const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> c{"success_rate", "psnr",       "ssim",    "lpips_proxy", "fvd_proxy",
                                          "hz",           "final_loss", "train_s", "eval_s",      "wall_s"};
  return c;
}

SweepRow collect_row(const SweepSpec& spec, const SweepRun& run) {
  SweepRow row;
  row.run = run.name;
  const YAML::Node resolved = YAML::Load(to_yaml(run.cfg));
  for (auto& k : spec.keys) row.values.push_back(resolved_value(resolved, k));
  RunState st = inspect_run(run);
  RunRecord rec = read_record(run.dir);
  if (!st.mismatch.empty()) row.status = "stale: " + st.mismatch;
  else if (rec.train == "failed" && !st.trained) row.status = "failed: " + rec.message;
  else if (!st.trained) row.status = st.step > 0 ? "partial (step " + std::to_string(st.step) + ")" : "not run";
  else if (st.evaluated) row.status = "ok";
  else if (rec.eval == "failed") row.status = "failed: " + rec.message;
  else row.status = "trained";
  if (!st.trained) return row;
  // final loss: the metrics.jsonl line of the last step.
  std::ifstream in(fs::path(run.dir) / "metrics.jsonl");
  for (std::string l; std::getline(in, l);) {
    try {
      auto j = nlohmann::json::parse(l);
      if (j.value("step", (int64_t)0) == run.cfg.train.steps && j["loss"].is_number()) row.metrics["final_loss"] = j["loss"];
    } catch (const std::exception&) {
    }
  }
  if (rec.train_s >= 0) row.metrics["train_s"] = rec.train_s;
  if (st.evaluated) {
    try {
      auto j = nlohmann::json::parse(read_text_file((fs::path(run.dir) / "report.json").string()));
      for (const char* k : {"success_rate", "psnr", "ssim", "lpips_proxy", "fvd_proxy", "hz"}) {
        if (!j.contains(k)) continue;
        const auto& v = j[k];
        if (v.is_number()) row.metrics[k] = v.get<double>();
        else if (v.is_object() && v.contains("policy") && v["policy"].is_number()) row.metrics[k] = v["policy"].get<double>();
      }
    } catch (const std::exception&) {
      row.status = "failed: report.json unreadable";
    }
    if (rec.eval_s >= 0) row.metrics["eval_s"] = rec.eval_s;
  }
  if (rec.train_s >= 0 && (st.evaluated ? rec.eval_s >= 0 : true))
    row.metrics["wall_s"] = rec.train_s + (st.evaluated ? rec.eval_s : 0.0);
  return row;
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return o + "\"";
}

std::string md_field(std::string s) {
  for (auto& c : s)
    if (c == '|' || c == '\n') c = ' ';
  return s.size() > 90 ? s.substr(0, 87) + "..." : s;
}

}  // namespace

std::vector<SweepRow> write_sweep_tables(const SweepSpec& spec) {
  std::vector<SweepRow> rows;
  for (auto& r : spec.runs) rows.push_back(collect_row(spec, r));
  std::vector<std::string> head{"run"};
  head.insert(head.end(), spec.keys.begin(), spec.keys.end());
  head.push_back("status");
  for (auto& m : metric_columns()) head.push_back(m);
  std::string csv, md = "# sweep " + spec.name + "\n\nbase: `" + spec.base + "`, sweep file: `" + spec.file +
                        "`. Metrics from each run's report.json (`rynn eval`); blank/n/a: not measured.\n\n|";
  for (size_t i = 0; i < head.size(); ++i) {
    csv += (i ? "," : "") + csv_field(head[i]);
    md += " " + head[i] + " |";
  }
  csv += "\n";
  md += "\n|";
  for (size_t i = 0; i < head.size(); ++i) md += i == 0 || i == spec.keys.size() + 1 ? "---|" : i <= spec.keys.size() ? ":---:|" : "---:|";
  md += "\n";
  for (auto& r : rows) {
    std::vector<std::string> cells{r.run};
    cells.insert(cells.end(), r.values.begin(), r.values.end());
    cells.push_back(r.status);
    std::vector<std::string> md_cells = cells;
    for (auto& m : metric_columns()) {
      auto it = r.metrics.find(m);
      cells.push_back(it == r.metrics.end() ? "" : fmt("%.6g", it->second));
      md_cells.push_back(it == r.metrics.end() ? "n/a" : fmt(m == "success_rate" ? "%.3f" : "%.4g", it->second));
    }
    for (size_t i = 0; i < cells.size(); ++i) csv += (i ? "," : "") + csv_field(cells[i]);
    csv += "\n";
    md += "|";
    for (auto& c : md_cells) md += " " + md_field(c) + " |";
    md += "\n";
  }
  fs::create_directories(spec.dir);
  write_file_atomic((fs::path(spec.dir) / "table.csv").string(), csv);
  write_file_atomic((fs::path(spec.dir) / "table.md").string(), md);
  return rows;
}

}  // namespace rynn::train
