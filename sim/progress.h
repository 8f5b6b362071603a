#pragma once
// How far one episode got toward its task's goals, beyond success: did the grip site come near the object a
// goal names, did that object leave the table, which object moved first (the instruction's, or another)? A
// policy that fails every trial can fail by reaching for the wrong object, by missing the grasp or by
// dropping the object short of its place; success alone does not say which. Read from privileged sim state.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "sim/task.h"

namespace rynn::sim {

class Env;

constexpr double kReachedM = 0.05;  // grip site within this of the goal's point: "reached"
constexpr double kLiftedM = 0.03;   // the goal's object this far above where it started: "lifted" (the expert's test)
constexpr double kMovedM = 0.02;    // a movable object this far from its start has "moved" (the distractor test)

struct GoalProgress {
  std::string target;  // the body or site the goal is about: its object, the drawer handle or the button
  double reach_m = std::numeric_limits<double>::infinity();  // closest the grip site came to target (m)
  double lift_m = 0;   // highest target rose above its start (m); 0 for goals without a pick (drawer, button)
  bool pick = false;   // kOn / kInside: the goal is met by picking target up
  bool met = false;    // the goal held at the last step seen
  // Pick goals on the Panda: the grip site's distance to target (m) at the best of the episode's grasps, the
  // smallest over the steps at which the policy began to command a close (gripper action above 0.5 after one at
  // or below it) while the goal was not met; infinity when it never did. Tells "closed off the object" from
  // "never closed".
  double close_m = std::numeric_limits<double>::infinity();
  // At that grasp: grip site minus the target's point (m, world x forward, y left, z up; |close_offset| =
  // close_m): which way the grasp missed (a descent that stopped high, a reach short in depth). Zeros when
  // close_m is infinite.
  std::array<double, 3> close_offset{0, 0, 0};
  // When it got there: the first step (policy actions taken, 0 before the first) at which the grip site came
  // within kReachedM of target, target was lifted kLiftedM (pick goals), and the goal held; -1: never. Tells a
  // Long trial that ran out of time after its first item from one that stalled early.
  int reached_step = -1, lifted_step = -1, met_step = -1;
};

struct Progress {
  std::vector<GoalProgress> goals;  // in TaskDef::goals order
  std::string first_moved;          // first movable object to move > kMovedM; empty when none did
  std::string distractor_moved;     // the first distractor that moved (Env::moved_distractor); empty when none
  int goals_met() const;
  // The furthest stage of the first goal not met: "none", "reached", "lifted" (pick goals only); when every goal
  // holds, "done", or "disturbed" if a distractor moved on the way (the trial fails: Env::success).
  std::string stage() const;
  // Whether any goal got that far: a met goal counts as reached (and, a pick goal, as lifted), so a Long trial
  // that placed its first item and never reached the second is counted, though its stage is the second's "none".
  bool reached() const;  // a goal met, or stage() is at least "reached"
  bool lifted() const;   // a pick goal met, or stage() is "lifted", "done" or "disturbed"
  // first_moved is set and is none of the goals' objects (for a drawer or button goal: any object).
  bool wrong_first() const;
};

// Folds an episode's states, one update per step, into its Progress.
class ProgressTracker {
 public:
  explicit ProgressTracker(const Env& env);  // after Env::reset: object starts come from Env::start_pos
  void update(const Env& env);
  const Progress& progress() const { return p_; }

 private:
  std::vector<std::string> movable_;
  Progress p_;
  int step_ = -1;           // updates seen - 1: the policy actions taken before this state
  int grip_actuator_ = -1;  // the Panda's left finger actuator (SO100: none, no grasp distances)
  bool closing_ = false;    // the last command closed the gripper
};

}  // namespace rynn::sim
