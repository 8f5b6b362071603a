#include "sim/progress.h"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "sim/env.h"
#include "sim/goals.h"
#include "sim/panda.h"

namespace rynn::sim {

namespace {
double dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
// Where a goal's grip point is: the drawer's handle, else the body the goal is about.
std::array<double, 3> goal_point(const Env& env, const Goal& g) {
  if (g.kind == Goal::kDrawerOpen) return env.site_pos(g.ref + "_handlesite");
  if (g.kind == Goal::kButtonPressed) return env.body_pos(g.ref);
  return env.body_pos(g.obj);
}
}  // namespace

int Progress::goals_met() const {
  return static_cast<int>(std::count_if(goals.begin(), goals.end(), [](const GoalProgress& g) { return g.met; }));
}

std::string Progress::stage() const {
  for (const auto& g : goals) {
    if (g.met) continue;
    if (g.pick && g.lift_m > kLiftedM) return "lifted";
    return g.reach_m < kReachedM ? "reached" : "none";
  }
  return distractor_moved.empty() ? "done" : "disturbed";
}

bool Progress::reached() const { return goals_met() > 0 || stage() != "none"; }

bool Progress::lifted() const {
  for (const auto& g : goals)
    if (g.met && g.pick) return true;
  const std::string s = stage();
  return s == "lifted" || s == "done" || s == "disturbed";
}

bool Progress::wrong_first() const {
  if (first_moved.empty()) return false;
  for (const auto& g : goals)
    if (g.target == first_moved) return false;
  return true;
}

ProgressTracker::ProgressTracker(const Env& env) {
  for (const auto& o : env.def().objects)
    if (o.movable) movable_.push_back(o.name);
  for (const auto& g : env.def().goals) {
    GoalProgress gp;
    gp.target = g.kind == Goal::kDrawerOpen ? g.ref + "_handle" : g.kind == Goal::kButtonPressed ? g.ref : g.obj;
    gp.pick = g.kind == Goal::kOn || g.kind == Goal::kInside;
    p_.goals.push_back(gp);
  }
  grip_actuator_ = mj_name2id(env.model(), mjOBJ_ACTUATOR, "panda_grip_l");
  update(env);
}

void ProgressTracker::update(const Env& env) {
  ++step_;
  const auto grip = env.eef_pos();
  const auto& goals = env.def().goals;
  bool closing = false;  // the command switched to closing at this step
  if (grip_actuator_ >= 0) {
    // Env::step sets the finger target kFingerOpen (1 - a) / 2 from the gripper action a: a > 0.5 is below a quarter.
    const bool now = env.data()->ctrl[grip_actuator_] < panda::kFingerOpen / 4;
    closing = now && !closing_;
    closing_ = now;
  }
  for (size_t i = 0; i < goals.size(); ++i) {
    GoalProgress& gp = p_.goals[i];
    const Goal& g = goals[i];
    const auto point = goal_point(env, g);
    const double d = dist(grip, point);
    gp.reach_m = std::min(gp.reach_m, d);
    if (closing && gp.pick && !gp.met && d < gp.close_m) {
      gp.close_m = d;
      for (int k = 0; k < 3; ++k) gp.close_offset[k] = grip[k] - point[k];
    }
    if (gp.pick) gp.lift_m = std::max(gp.lift_m, env.body_pos(g.obj)[2] - env.start_pos(g.obj)[2]);
    gp.met = goal_met(env, g);
    if (gp.reached_step < 0 && d < kReachedM) gp.reached_step = step_;
    if (gp.lifted_step < 0 && gp.pick && gp.lift_m > kLiftedM) gp.lifted_step = step_;
    if (gp.met_step < 0 && gp.met) gp.met_step = step_;
  }
  if (p_.distractor_moved.empty()) p_.distractor_moved = env.moved_distractor();
  if (p_.first_moved.empty()) {
    double most = kMovedM;  // when two pass the threshold in one step, the one that moved further
    for (const auto& n : movable_) {
      const double d = dist(env.body_pos(n), env.start_pos(n));
      if (d > most) {
        most = d;
        p_.first_moved = n;
      }
    }
  }
}

}  // namespace rynn::sim
