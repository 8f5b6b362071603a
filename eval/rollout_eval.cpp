#include "eval/rollout_eval.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "core/check.h"
#include "core/progress.h"
#include "eval/rollout_video.h"
#include "sim/progress.h"

namespace rynn::eval {

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// File-name safe version of a task name.
std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '_';
  return o;
}

// One episode, the same sequence as sim::run_episode (policy reset, env reset, wait steps, policy loop),
// plus timing and optional recording.
// start: a recorded state to begin from instead of evaluation state init (RolloutEvalOptions::start_states).
EpisodeResult run_one(sim::Env& env, sim::Policy& policy, int init, const std::vector<double>* start,
                      const RolloutEvalOptions& opt, RolloutVideo* video) {
  EpisodeResult r;
  r.init_index = init;
  policy.reset();
  sim::Observation obs = start ? env.reset_state(*start) : env.reset(init);
  const bool panda = env.info().action_dim == 7;
  for (int k = 0; k < opt.wait_steps && !env.diverged(); ++k) {
    std::vector<float> wait = panda ? std::vector<float>{0, 0, 0, 0, 0, 0, -1} : obs.state;
    obs = env.step(wait);
  }
  sim::ProgressTracker progress(env);
  const int limit = env.info().max_steps;
  bool success = false;
  const auto loop0 = Clock::now();
  for (int t = 0; t < limit && !env.diverged(); ++t) {
    if (video) video->add(obs);
    const auto p0 = Clock::now();
    std::vector<float> a = policy.act(obs);
    r.policy_s += seconds(p0, Clock::now());
    ++r.length;
    obs = env.step(a);
    if (env.diverged()) break;
    progress.update(env);
    if (env.success()) {
      success = true;
      break;
    }
  }
  r.progress = progress.progress();
  r.total_s = seconds(loop0, Clock::now());
  if (video) video->add(obs);
  r.diverged = env.diverged();
  r.success = success && !r.diverged;
  return r;
}

}  // namespace

std::string task_setting(const sim::TaskDef& d) {
  if (d.robot != sim::Robot::kSo100) return "";
  if (!d.distractors.empty()) return "distractor";
  return d.goals.size() > 1 ? "multi_target" : "single";
}

SuccessStats summarize(const std::vector<EpisodeResult>& episodes) {
  SuccessStats s;
  double steps = 0, pol = 0, tot = 0;
  for (const auto& e : episodes) {
    s.successes += e.success;
    s.diverged += e.diverged;
    s.reached += e.progress.reached();
    s.lifted += e.progress.lifted();
    s.wrong_first += e.progress.wrong_first();
    s.goals_met += e.progress.goals_met();
    s.goals += static_cast<int>(e.progress.goals.size());
    steps += e.length;
    pol += e.policy_s;
    tot += e.total_s;
  }
  s.trials = static_cast<int>(episodes.size());
  s.success_rate = s.trials ? static_cast<double>(s.successes) / s.trials : 0.0;
  s.ci95 = wilson_interval(s.successes, s.trials);
  s.mean_length = s.trials ? steps / s.trials : 0.0;
  s.hz_policy = pol > 0 ? steps / pol : 0.0;
  s.hz_total = tot > 0 ? steps / tot : 0.0;
  return s;
}

int task_trials(const RolloutEvalOptions& opt, int task) {
  const auto it = opt.start_states.find(task);
  return it == opt.start_states.end() ? opt.trials : std::min(opt.trials, static_cast<int>(it->second.size()));
}

namespace {
// evaluate_task with a callback after each finished episode (called under a lock).
TaskResult evaluate_task_notify(const std::string& suite, int task, const PolicyFactory& factory,
                                const RolloutEvalOptions& opt, const std::function<void(const EpisodeResult&)>& done) {
  RYNN_CHECK(factory) << "evaluate_task: no policy factory";
  RYNN_CHECK(opt.trials >= 1) << "trials = " << opt.trials;
  const auto st = opt.start_states.find(task);
  const std::vector<std::vector<double>>* starts = st == opt.start_states.end() ? nullptr : &st->second;
  if (starts && starts->empty()) throw_error("eval: ", suite, " task ", task, ": no recorded start states");
  if (!starts && (opt.first_init < 0 || opt.first_init + opt.trials > sim::kNumInitStates))
    throw_error("eval: initial states ", opt.first_init, "..", opt.first_init + opt.trials - 1,
                " out of range: each task has ", sim::kNumInitStates);
  const int trials = task_trials(opt, task);
  if (opt.videos_per_task > 0) {
    if (opt.video_dir.empty()) throw_error("eval: videos_per_task > 0 needs a video directory");
    if (opt.res <= 0) throw_error("eval: videos need rendering (res > 0)");
    std::filesystem::create_directories(opt.video_dir);
  }
  int threads = opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, trials));

  TaskResult out;
  out.episodes.resize(trials);
  std::atomic<int> next{0};
  std::mutex mu;
  std::exception_ptr error;
  auto worker = [&](int thread) {
    try {
      auto env = sim::Env::make(suite, task, opt.res);
      if (thread == 0) {
        std::lock_guard<std::mutex> lock(mu);
        out.info = env->info();
        out.setting = task_setting(env->def());
      }
      std::unique_ptr<sim::Policy> shared;
      if (!opt.policy_per_episode) shared = factory({*env, env->info(), thread, -1});
      for (int i = next++; i < trials; i = next++) {
        {
          std::lock_guard<std::mutex> lock(mu);
          if (error) return;
        }
        const int init = starts ? i : opt.first_init + i;
        std::unique_ptr<sim::Policy> own;
        if (opt.policy_per_episode) own = factory({*env, env->info(), thread, init});
        sim::Policy* policy = opt.policy_per_episode ? own.get() : shared.get();
        RYNN_CHECK(policy) << "the policy factory returned null";
        std::unique_ptr<RolloutVideo> video;
        std::string path;
        if (i < opt.videos_per_task) {
          path = opt.video_dir + "/" + slug(suite) + "_task" + std::to_string(task) + "_" + slug(env->info().name) +
                 (starts ? "_start" : "_init") + std::to_string(init) + ".mp4";
          const std::string title =
              env->info().instruction + (opt.video_note.empty() ? std::string() : " " + opt.video_note);
          video = std::make_unique<RolloutVideo>(path, title, opt.video_fps);
        }
        EpisodeResult r = run_one(*env, *policy, init, starts ? &(*starts)[i] : nullptr, opt, video.get());
        if (video) {
          video->finish(r.success, r.diverged, r.length);
          r.video = path;
        }
        out.episodes[i] = r;
        if (done) {
          std::lock_guard<std::mutex> lock(mu);
          done(r);
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < threads; ++k) pool.emplace_back(worker, k);
  worker(0);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  out.stats = summarize(out.episodes);
  return out;
}
}  // namespace

TaskResult evaluate_task(const std::string& suite, int task, const PolicyFactory& factory,
                         const RolloutEvalOptions& opt) {
  return evaluate_task_notify(suite, task, factory, opt, nullptr);
}

SuiteResult evaluate_suite(const std::string& suite, const std::vector<int>& tasks, const PolicyFactory& factory,
                           const RolloutEvalOptions& opt) {
  const auto infos = sim::tasks(suite);  // throws for an unknown suite
  std::vector<int> ids = tasks;
  if (ids.empty())
    for (const auto& t : infos) ids.push_back(t.id);
  for (int id : ids)
    if (id < 0 || id >= static_cast<int>(infos.size()))
      throw_error("eval: suite ", suite, " has tasks 0..", infos.size() - 1, ", not ", id);
  SuiteResult s;
  s.suite = suite;
  const auto t0 = Clock::now();
  std::vector<EpisodeResult> all;
  std::vector<std::string> order;
  std::vector<std::vector<EpisodeResult>> by_setting;
  std::unique_ptr<Progress> bar;
  int64_t finished = 0, successes = 0;
  int64_t total = 0;
  for (int id : ids) total += task_trials(opt, id);
  if (opt.progress) bar = std::make_unique<Progress>("eval " + suite, total);
  auto done = [&](const EpisodeResult& r) {
    ++finished;
    successes += r.success;
    bar->update(finished, std::to_string(successes) + "/" + std::to_string(finished) + " success");
  };
  for (int id : ids) {
    s.tasks.push_back(evaluate_task_notify(suite, id, factory, opt, bar ? std::function<void(const EpisodeResult&)>(done) : nullptr));
    const TaskResult& tr = s.tasks.back();
    all.insert(all.end(), tr.episodes.begin(), tr.episodes.end());
    s.mean_task_success += tr.stats.success_rate / static_cast<double>(ids.size());
    if (!tr.setting.empty()) {
      auto it = std::find(order.begin(), order.end(), tr.setting);
      if (it == order.end()) {
        order.push_back(tr.setting);
        by_setting.emplace_back();
        it = order.end() - 1;
      }
      auto& v = by_setting[it - order.begin()];
      v.insert(v.end(), tr.episodes.begin(), tr.episodes.end());
    }
  }
  if (bar) bar->finish(std::to_string(successes) + "/" + std::to_string(finished) + " success");
  s.stats = summarize(all);
  for (size_t i = 0; i < order.size(); ++i) s.settings.push_back({order[i], summarize(by_setting[i])});
  s.wall_s = seconds(t0, Clock::now());
  return s;
}

}  // namespace rynn::eval
