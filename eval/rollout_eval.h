#pragma once
// Closed-loop evaluation in the sim benchmark, LIBERO protocol (REFERENCE.md 2): for each task, `trials`
// episodes from the task's fixed initial states first_init .. first_init+trials-1; each episode resets,
// sends `wait_steps` wait actions ([0,0,0,0,0,0,-1] for the Panda, the current joint state for SO100), then
// the policy until success, divergence or the task's max_steps. Episodes of one task run on `threads`
// threads, each with its own Env and its own policy from the factory; results are indexed by initial state
// so they do not depend on scheduling. Success rates carry a 95% Wilson interval.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "eval/confidence.h"
#include "sim/env.h"
#include "sim/progress.h"
#include "sim/policy.h"
#include "sim/task.h"

namespace rynn::eval {

// What a policy factory is told. init_index >= 0 when the policy is made for one episode
// (RolloutEvalOptions::policy_per_episode), -1 when it serves every episode of one thread.
struct PolicyRequest {
  const sim::Env& env;  // the thread's Env (experts read privileged state from it)
  const sim::TaskInfo& task;
  int thread = 0;
  int init_index = -1;
};
using PolicyFactory = std::function<std::unique_ptr<sim::Policy>(const PolicyRequest&)>;

struct RolloutEvalOptions {
  int trials = 50;
  int first_init = 0;
  int wait_steps = 10;
  int res = 128;                    // rendered image size; 0 = no images (privileged policies only)
  int threads = 2;                  // <= 0: hardware concurrency
  bool policy_per_episode = false;  // call the factory per episode (seeded experts: scheduling-independent)
  int videos_per_task = 0;          // record the first N trials of each task to mp4
  std::string video_dir;            // where the videos go (required when videos_per_task > 0)
  double video_fps = 20.0;
  std::string video_note;           // appended to the instruction in video captions, e.g. "[blind]"
  bool progress = false;            // evaluate_suite: a progress bar (episodes done, successes, ETA) on stderr
  // Task id -> recorded sim states (sim::Env::sim_state, e.g. the first states of training demos). A task listed
  // here runs min(trials, count) episodes, episode i from its i-th state instead of evaluation state
  // first_init + i: success on the layouts a policy was trained on, against the held-out evaluation states.
  std::map<int, std::vector<std::vector<double>>> start_states;
};

// Episodes evaluate_task runs for `task`: opt.trials, or fewer when start_states has fewer for it.
int task_trials(const RolloutEvalOptions& opt, int task);

struct EpisodeResult {
  int init_index = 0;       // the evaluation state, or the index into RolloutEvalOptions::start_states
  bool success = false, diverged = false;
  int length = 0;           // policy steps (wait steps not counted)
  double policy_s = 0;      // time inside Policy::act
  double total_s = 0;       // time of the policy loop (act + env step + rendering)
  std::string video;        // path of the mp4, empty when not recorded
  sim::Progress progress;   // how far it got: reach, lift, goals met, the first object moved (sim/progress.h)
};

// Success statistics of a group of episodes.
struct SuccessStats {
  int successes = 0, trials = 0, diverged = 0;
  // Progress::reached() / lifted() of the episodes (at least that stage);
  // wrong_first: the first object moved is none the goals name.
  int reached = 0, lifted = 0, wrong_first = 0;
  int goals_met = 0, goals = 0;  // goals held at the end, of all the episodes' goals (Long: two a trial)
  double success_rate = 0;
  Interval ci95;
  double mean_length = 0;                 // policy steps per episode
  double hz_policy = 0, hz_total = 0;     // actions per second: policy time only / whole loop
};

struct TaskResult {
  sim::TaskInfo info;
  std::string setting;  // SO100: "single", "multi_target" or "distractor"; empty for LIBERO-style suites
  std::vector<EpisodeResult> episodes;  // in initial-state order
  SuccessStats stats;
};

struct SettingResult {
  std::string setting;
  SuccessStats stats;
};

struct SuiteResult {
  std::string suite;
  std::vector<TaskResult> tasks;
  SuccessStats stats;                    // pooled over the suite's episodes
  double mean_task_success = 0;          // average of per-task rates (the paper's suite number)
  std::vector<SettingResult> settings;   // SO100 suites: per setting; empty otherwise
  double wall_s = 0;
};

// "single" / "multi_target" / "distractor" for SO100 tasks (from the task's distractors and goal count),
// "" for Panda tasks.
std::string task_setting(const sim::TaskDef& def);

// Pools episodes into statistics.
SuccessStats summarize(const std::vector<EpisodeResult>& episodes);

TaskResult evaluate_task(const std::string& suite, int task, const PolicyFactory& factory,
                         const RolloutEvalOptions& opt = {});
// tasks empty = all tasks of the suite.
SuiteResult evaluate_suite(const std::string& suite, const std::vector<int>& tasks, const PolicyFactory& factory,
                           const RolloutEvalOptions& opt = {});

}  // namespace rynn::eval
