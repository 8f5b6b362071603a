// Episode progress (sim/progress.h): what the tracker reads from the sim along real expert episodes, and the
// stage / wrong-object rules on hand-made Progress values.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/env.h"
#include "sim/progress.h"

#include <mujoco/mujoco.h>

using namespace rynn::sim;

namespace {
// Runs goal/`task`'s expert from evaluation state `init`, tracking progress, until success, the step limit, or
// `stop` says so.
template <class Stop>
Progress run(int task, int init, Stop stop) {
  auto env = Env::make("goal", task, 0);
  Observation o = env->reset(init);
  auto expert = make_expert(*env, 7);
  ProgressTracker tr(*env);
  for (int t = 0; t < env->info().max_steps && !env->success() && !stop(tr.progress()); ++t) {
    o = env->step(expert->act(o));
    tr.update(*env);
  }
  return tr.progress();
}
Progress run(int task, int init) {
  return run(task, init, [](const Progress&) { return false; });
}
}  // namespace

TEST(SimProgress, ExpertPickAndPlaceIsDoneAndMovesItsObjectFirst) {
  // goal/2 puts the bowl on the plate, goal/3 the red block: the same scene, different first objects.
  for (auto [task, obj] : {std::pair{2, "bowl"}, std::pair{3, "red_block"}}) {
    const Progress p = run(task, 1);
    ASSERT_EQ(p.goals.size(), 1u);
    EXPECT_EQ(p.goals[0].target, obj);
    EXPECT_TRUE(p.goals[0].pick);
    EXPECT_TRUE(p.goals[0].met) << obj;
    EXPECT_EQ(p.goals_met(), 1);
    EXPECT_EQ(p.stage(), "done") << obj;
    EXPECT_LT(p.goals[0].reach_m, kReachedM) << obj;
    EXPECT_GT(p.goals[0].lift_m, kLiftedM) << obj;
    EXPECT_LT(p.goals[0].close_m, 0.02) << obj;  // the expert closes with the object between its fingers
    EXPECT_EQ(p.first_moved, obj);
    EXPECT_FALSE(p.wrong_first());
    // Reached, then lifted, then placed, in that order, and each within the run.
    EXPECT_GE(p.goals[0].reached_step, 1) << obj;  // the home pose is away from the object
    EXPECT_GT(p.goals[0].lifted_step, p.goals[0].reached_step) << obj;
    EXPECT_GT(p.goals[0].met_step, p.goals[0].lifted_step) << obj;
    EXPECT_LE(p.goals[0].met_step, Env::make("goal", task, 0)->info().max_steps) << obj;
  }
}

TEST(SimProgress, CarriedButNotPlacedIsLifted) {
  // Stop the expert once the block is 5 cm up, before it is over the plate.
  const Progress p = run(3, 2, [](const Progress& q) { return q.goals[0].lift_m > 0.05; });
  EXPECT_FALSE(p.goals[0].met);
  EXPECT_EQ(p.goals_met(), 0);
  EXPECT_EQ(p.stage(), "lifted");
  EXPECT_EQ(p.first_moved, "red_block");
}

TEST(SimProgress, DoingNothingReachesNothing) {
  auto env = Env::make("goal", 2, 0);
  env->reset(0);
  ProgressTracker tr(*env);
  for (int t = 0; t < 20; ++t) {
    env->step({0, 0, 0, 0, 0, 0, -1});
    tr.update(*env);
  }
  const Progress& p = tr.progress();
  EXPECT_EQ(p.stage(), "none");
  EXPECT_GT(p.goals[0].reach_m, kReachedM);  // the home pose is well away from the bowl
  EXPECT_LT(p.goals[0].lift_m, 0.005);
  EXPECT_TRUE(std::isinf(p.goals[0].close_m));  // the gripper was never told to close
  EXPECT_EQ(p.goals[0].reached_step, -1);
  EXPECT_EQ(p.goals[0].lifted_step, -1);
  EXPECT_EQ(p.goals[0].met_step, -1);
  EXPECT_TRUE(p.first_moved.empty());
  EXPECT_FALSE(p.wrong_first());
}

TEST(SimProgress, CloseDistanceIsTheBestOfTheClosesAwayFromTheObject) {
  auto env = Env::make("goal", 2, 0);
  env->reset(0);
  ProgressTracker tr(*env);
  auto step = [&](float grip) {
    env->step({0, 0, 0, 0, 0, 0, grip});
    tr.update(*env);
  };
  auto dist_now = [&] {
    auto a = env->eef_pos(), b = env->body_pos("bowl");
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
  };
  step(0.0f);  // half open (the drawer demos' 0) is not a close
  EXPECT_TRUE(std::isinf(tr.progress().goals[0].close_m));
  step(1.0f);  // closes at the home pose, far from the bowl
  const double first = dist_now();
  EXPECT_NEAR(tr.progress().goals[0].close_m, first, 1e-12);
  EXPECT_GT(first, kReachedM);
  for (int t = 0; t < 5; ++t) step(1.0f);  // still closed: no new close
  EXPECT_NEAR(tr.progress().goals[0].close_m, first, 1e-12);
  // Open, move down toward the table (nearer the bowl's height), close again: the nearer close counts.
  step(-1.0f);
  for (int t = 0; t < 15; ++t) {
    env->step({0, 0, -1, 0, 0, 0, -1});
    tr.update(*env);
  }
  ASSERT_LT(dist_now(), first);
  step(1.0f);
  EXPECT_NEAR(tr.progress().goals[0].close_m, dist_now(), 1e-12);
  // Its offset: the grip site minus the bowl, component by component, of length close_m.
  const auto& off = tr.progress().goals[0].close_offset;
  const auto a = env->eef_pos(), b = env->body_pos("bowl");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(off[k], a[k] - b[k], 1e-12) << k;
  EXPECT_NEAR(std::sqrt(off[0] * off[0] + off[1] * off[1] + off[2] * off[2]), tr.progress().goals[0].close_m, 1e-12);
  EXPECT_GT(off[2], 0.0);  // the grip site is above the bowl
}

TEST(SimProgress, DrawerGoalReachesTheHandle) {
  const Progress p = run(0, 4);  // goal/0: open the drawer
  ASSERT_EQ(p.goals.size(), 1u);
  EXPECT_FALSE(p.goals[0].pick);
  EXPECT_EQ(p.stage(), "done");
  EXPECT_LT(p.goals[0].reach_m, kReachedM);
  EXPECT_EQ(p.goals[0].lift_m, 0.0);
}

TEST(SimProgress, StageAndWrongObjectRules) {
  Progress p;
  p.goals = {{"bowl", 0.2, 0.0, true, false}};
  EXPECT_EQ(p.stage(), "none");
  p.goals[0].reach_m = 0.01;
  EXPECT_EQ(p.stage(), "reached");
  p.goals[0].lift_m = 0.04;
  EXPECT_EQ(p.stage(), "lifted");
  p.goals[0].met = true;
  EXPECT_EQ(p.stage(), "done");
  p.distractor_moved = "lemon";
  EXPECT_EQ(p.stage(), "disturbed");
  p.distractor_moved.clear();
  // Two goals, the first met: the stage is the second's.
  p.goals.push_back({"button", 0.03, 0.0, false, false});
  EXPECT_EQ(p.goals_met(), 1);
  EXPECT_EQ(p.stage(), "reached");
  p.goals[1].lift_m = 0.1;  // a lift does not count for a goal without a pick
  EXPECT_EQ(p.stage(), "reached");
  EXPECT_FALSE(p.wrong_first());  // nothing moved
  p.first_moved = "plate";
  EXPECT_TRUE(p.wrong_first());
  p.first_moved = "bowl";
  EXPECT_FALSE(p.wrong_first());
  // Long's two picks, the first placed and the second never approached: the stage is the second's "none", but
  // the trial did reach and lift (the task's reached / lifted counts).
  Progress two;
  two.goals = {{"soup", 0.01, 0.15, true, true}, {"sauce", 0.09, 0.0, true, false}};
  EXPECT_EQ(two.stage(), "none");
  EXPECT_TRUE(two.reached());
  EXPECT_TRUE(two.lifted());
  two.goals[0].met = false;
  two.goals[0].lift_m = 0.0;
  EXPECT_EQ(two.stage(), "reached");
  EXPECT_TRUE(two.reached());
  EXPECT_FALSE(two.lifted());
  two.goals[0].reach_m = 0.2;
  EXPECT_FALSE(two.reached());
  // A met goal without a pick (a drawer) is reached, not lifted.
  Progress drawer;
  drawer.goals = {{"drawer_handle", 0.01, 0.0, false, true}, {"bowl", 0.2, 0.0, true, false}};
  EXPECT_TRUE(drawer.reached());
  EXPECT_FALSE(drawer.lifted());
}

// SO100 with distractors: the expert finishes without touching them ("done"); with a distractor then pushed
// 5 cm along the table the goals still hold, but the trial fails (Env::success) and the stage says why.
TEST(SimProgress, MovedDistractorIsDisturbedNotDone) {
  auto env = Env::make("so100_block", 2, 0);
  ASSERT_FALSE(env->def().distractors.empty());
  Observation o = env->reset(5);
  auto expert = make_expert(*env, 7);
  ProgressTracker tr(*env);
  for (int t = 0; t < env->info().max_steps && !env->success(); ++t) {
    o = env->step(expert->act(o));
    tr.update(*env);
  }
  ASSERT_TRUE(env->success());
  EXPECT_EQ(tr.progress().stage(), "done");
  EXPECT_TRUE(tr.progress().distractor_moved.empty());

  const std::string d = env->def().distractors[0];
  const mjModel* m = env->model();
  const int body = mj_name2id(m, mjOBJ_BODY, d.c_str());
  ASSERT_GE(body, 0);
  const int qadr = m->jnt_qposadr[m->body_jntadr[body]];  // its free joint: x, y, z, quaternion
  std::vector<double> s = env->sim_state();
  s[1 + qadr] += 0.05;  // sim_state = [time, qpos, qvel]
  env->set_sim_state(s);
  tr.update(*env);
  EXPECT_EQ(env->moved_distractor(), d);
  EXPECT_FALSE(env->success());
  EXPECT_EQ(tr.progress().distractor_moved, d);
  EXPECT_EQ(tr.progress().goals_met(), (int)tr.progress().goals.size());
  EXPECT_EQ(tr.progress().stage(), "disturbed");
}
