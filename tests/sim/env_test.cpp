// The sim environment: registry, errors, rendering orientation, determinism, control, divergence.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/check.h"
#include "sim/env.h"

using namespace rynn::sim;

namespace {
double mean_channel(const std::vector<uint8_t>& img, int res, int row0, int row1, int ch) {
  double s = 0;
  for (int y = row0; y < row1; ++y)
    for (int x = 0; x < res; ++x) s += img[(static_cast<size_t>(y) * res + x) * 3 + ch];
  return s / ((row1 - row0) * res);
}
}  // namespace

TEST(SimRegistry, SuitesAndStepLimits) {
  auto names = suite_names();
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[0], "spatial");
  EXPECT_EQ(names[3], "long");
  const std::pair<const char*, int> limits[] = {{"spatial", 220}, {"object", 280}, {"goal", 300}, {"long", 520}};
  for (auto [suite, steps] : limits) {
    auto ts = tasks(suite);
    ASSERT_EQ(ts.size(), 10u) << suite;
    for (size_t i = 0; i < ts.size(); ++i) {
      EXPECT_EQ(ts[i].max_steps, steps) << suite;
      EXPECT_EQ(ts[i].id, static_cast<int>(i));
      EXPECT_EQ(ts[i].action_dim, 7);
      EXPECT_FALSE(ts[i].instruction.empty());
    }
  }
  EXPECT_EQ(tasks("spatial")[3].instruction, "pick up the black bowl on the cookie box and place it on the plate");
  EXPECT_EQ(tasks("so100_block").size(), 3u);
  EXPECT_EQ(tasks("so100_strawberry")[1].action_dim, 6);
}

TEST(SimRegistry, BadSuiteAndTaskAreUserErrors) {
  try {
    tasks("libero_90");
    FAIL() << "no error";
  } catch (const rynn::Error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("libero_90"), std::string::npos) << m;
    EXPECT_NE(m.find("spatial"), std::string::npos) << m;
    EXPECT_NE(m.find("so100_strawberry"), std::string::npos) << m;
  }
  EXPECT_THROW(Env::make("nosuch", 0, 0), rynn::Error);
  try {
    Env::make("goal", 10, 0);
    FAIL() << "no error";
  } catch (const rynn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("0..9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Env::make("goal", -1, 0), rynn::Error);
  auto env = Env::make("goal", 0, 0);
  EXPECT_THROW(env->reset(50), rynn::Error);
  EXPECT_THROW(env->reset(-1), rynn::Error);
  env->reset(0);
  EXPECT_THROW(env->step({0, 0, 0}), rynn::Error);  // wrong action size
  EXPECT_THROW(env->set_sim_state({1.0, 2.0}), rynn::Error);
}

TEST(SimRender, ImagesAreUprightAndSized) {
  auto env = Env::make("spatial", 0, 64);
  Observation o = env->reset(0);
  ASSERT_EQ(o.height, 64);
  ASSERT_EQ(o.width, 64);
  ASSERT_EQ(o.front.size(), 64u * 64 * 3);
  ASSERT_EQ(o.wrist.size(), 64u * 64 * 3);
  // agentview looks down at the table from the front: the bottom rows are the brown table top (R > G > B),
  // the top rows show the grey wall behind the robot (about equal channels).
  const double r_bot = mean_channel(o.front, 64, 56, 64, 0), g_bot = mean_channel(o.front, 64, 56, 64, 1),
               b_bot = mean_channel(o.front, 64, 56, 64, 2);
  const double r_top = mean_channel(o.front, 64, 0, 6, 0), b_top = mean_channel(o.front, 64, 0, 6, 2);
  EXPECT_GT(r_bot, g_bot + 15);
  EXPECT_GT(g_bot, b_bot + 15);
  EXPECT_LT(std::abs(r_top - b_top), 25) << "top rows should be the grey wall";
  // The wrist camera looks down at the table from above: mostly table colour, not black or empty.
  EXPECT_GT(mean_channel(o.wrist, 64, 0, 64, 0), mean_channel(o.wrist, 64, 0, 64, 2) + 10);
}

TEST(SimRender, SpeedOneCore) {
  auto env = Env::make("goal", 2, 128);
  env->reset(0);
  const int n = 60;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) env->observe();  // two 128x128 frames each
  double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double fps = 2 * n / dt;
  std::printf("render: %.1f frames/s at 128x128 (%d frames in %.3f s)\n", fps, 2 * n, dt);
  EXPECT_GT(fps, 20.0);  // loose: the machine is shared; the figure itself is reported
}

TEST(SimEnv, DeterministicAndInitsDiffer) {
  auto a = Env::make("object", 2, 32), b = Env::make("object", 2, 32);
  Observation oa = a->reset(3), ob = b->reset(3);
  EXPECT_EQ(oa.front, ob.front);
  const std::vector<float> act = {0.3f, -0.2f, 0.1f, 0.0f, 0.1f, 0.0f, 1.0f};
  for (int i = 0; i < 5; ++i) {
    oa = a->step(act);
    ob = b->step(act);
  }
  EXPECT_EQ(oa.front, ob.front);
  EXPECT_EQ(oa.wrist, ob.wrist);
  EXPECT_EQ(oa.state, ob.state);
  EXPECT_EQ(a->sim_state(), b->sim_state());
  // A different initial state: a different scene and first frame.
  Observation o4 = b->reset(4);
  Observation o3 = a->reset(3);
  int differ = 0;
  for (size_t i = 0; i < o3.front.size(); ++i) differ += std::abs(int(o3.front[i]) - int(o4.front[i])) > 30;
  EXPECT_GT(differ, 30) << "initial states 3 and 4 look the same";
  EXPECT_NE(a->init_state(3), a->init_state(4));
  // Reset is exact: the same initial state after an episode gives the same first frame.
  for (int i = 0; i < 3; ++i) a->step(act);
  EXPECT_EQ(a->reset(3).front, o3.front);
}

TEST(SimEnv, StateLayoutAndControl) {
  auto env = Env::make("spatial", 2, 0);
  Observation o = env->reset(0);
  ASSERT_EQ(o.state.size(), 8u);
  ASSERT_EQ(o.joint_states.size(), 7u);
  EXPECT_TRUE(o.front.empty());
  EXPECT_EQ(env->sim_state_dim(), 1 + env->model()->nq + env->model()->nv);
  // Gripper starts open (+0.04, -0.04); eef pointing down (axis-angle norm near pi).
  EXPECT_NEAR(o.state[6], 0.04, 0.002);
  EXPECT_NEAR(o.state[7], -0.04, 0.002);
  EXPECT_NEAR(std::hypot(o.state[3], o.state[4], o.state[5]), M_PI, 0.3);
  // +x action for one step: moves +x by a fraction of 5 cm, y and z barely.
  const float x0 = o.state[0], y0 = o.state[1], z0 = o.state[2];
  o = env->step({1, 0, 0, 0, 0, 0, -1});
  EXPECT_GT(o.state[0] - x0, 0.004);
  EXPECT_LT(o.state[0] - x0, 0.05);
  for (int i = 0; i < 9; ++i) o = env->step({1, 0, 0, 0, 0, 0, -1});
  EXPECT_GT(o.state[0] - x0, 0.08);  // 0.5 s, accelerating towards ~0.3 m/s
  EXPECT_LT(o.state[0] - x0, 0.5);
  EXPECT_NEAR(o.state[1], y0, 0.01);
  EXPECT_NEAR(o.state[2], z0, 0.01);
  // Closing the gripper on nothing brings both fingers to 0.
  for (int i = 0; i < 10; ++i) o = env->step({0, 0, 0, 0, 0, 0, 1});
  EXPECT_LT(o.state[6], 0.003);
  EXPECT_GT(o.state[7], -0.003);
  // World-frame rotation: +z rotation action turns the gripper's x axis counter-clockwise seen from above.
  auto m0 = env->eef_mat();
  for (int i = 0; i < 3; ++i) env->step({0, 0, 0, 0, 0, 0.5f, 1});
  auto m1 = env->eef_mat();
  const double yaw0 = std::atan2(m0[3], m0[0]), yaw1 = std::atan2(m1[3], m1[0]);
  double dyaw = std::remainder(yaw1 - yaw0, 2 * M_PI);
  EXPECT_GT(dyaw, 0.08);
  EXPECT_LT(dyaw, 0.75 + 0.05);
}

TEST(SimEnv, NanActionAndExplodingStateFailCleanly) {
  auto env = Env::make("goal", 3, 16);
  env->reset(0);
  env->step({0, 0, 0, 0, 0, 0, -1});
  Observation before = env->observe();
  Observation o = env->step({NAN, 0, 0, 0, 0, 0, -1});
  EXPECT_TRUE(env->diverged());
  EXPECT_FALSE(env->success());
  EXPECT_EQ(o.state, before.state);
  o = env->step({0, 0, 0, 0, 0, 0, -1});  // further steps are no-ops, not crashes
  EXPECT_EQ(o.state, before.state);
  // A state that blows up in the physics is caught too.
  env->reset(1);
  EXPECT_FALSE(env->diverged());
  auto s = env->sim_state();
  for (int i = 1 + env->model()->nq; i < static_cast<int>(s.size()); ++i) s[i] = 1e12;
  env->set_sim_state(s);
  env->step({0, 0, 0, 0, 0, 0, -1});
  EXPECT_TRUE(env->diverged());
  EXPECT_FALSE(env->success());
  // Reset recovers.
  env->reset(1);
  EXPECT_FALSE(env->diverged());
  env->step({0, 0, 0, 0, 0, 0, -1});
  EXPECT_FALSE(env->diverged());
}

TEST(SimEnv, SimStateRoundTrip) {
  auto env = Env::make("long", 3, 0);
  env->reset(5);
  for (int i = 0; i < 4; ++i) env->step({0.2f, 0.1f, -0.3f, 0, 0, 0, -1});
  auto s = env->sim_state();
  auto st = env->observe().state;
  env->reset(0);
  env->set_sim_state(s);
  EXPECT_EQ(env->sim_state(), s);
  EXPECT_EQ(env->observe().state, st);
}

TEST(SimEnv, GroceriesKeepTheirRegionsUnlessShuffled) {
  // object / long: as LIBERO-Object's BDDL regions, item k starts within 2.5 cm (+ settling) of slot k in every
  // initial state; object_shuffled: the same tasks and seeds with a new slot order per initial state.
  const auto& def = suite_tasks("object")[0];
  ASSERT_EQ(def.suite, "object");
  EXPECT_EQ(def.seed, suite_tasks("object_shuffled")[0].seed);
  EXPECT_EQ(suite_tasks("object_shuffled")[0].suite, "object_shuffled");
  EXPECT_EQ(suite_tasks("long_shuffled")[2].suite, "long_shuffled");
  EXPECT_EQ(def.instruction, suite_tasks("object_shuffled")[0].instruction);
  auto fixed = Env::make("object", 0, 0), shuffled = Env::make("object_shuffled", 0, 0);
  auto slot_of = [&](const Env& e, const std::string& body) {
    auto p = e.body_pos(body);
    int best = -1;
    double bd = 1e9;
    for (size_t k = 0; k < def.slots.size(); ++k) {
      double d = std::hypot(p[0] - def.slots[k][0], p[1] - def.slots[k][1]);
      if (d < bd) bd = d, best = static_cast<int>(k);
    }
    return std::make_pair(best, bd);
  };
  std::set<int> shuffled_slots;
  double min_x = 1e9, max_x = -1e9;
  for (int init = 0; init < 12; ++init) {
    fixed->reset(init);
    auto [slot, dist] = slot_of(*fixed, "alphabet_soup");
    EXPECT_EQ(slot, 0) << "init " << init;
    EXPECT_LT(dist, 0.025 * std::sqrt(2.0) + 0.005) << "init " << init;
    min_x = std::min(min_x, fixed->body_pos("alphabet_soup")[0]);
    max_x = std::max(max_x, fixed->body_pos("alphabet_soup")[0]);
    shuffled->reset(init);
    shuffled_slots.insert(slot_of(*shuffled, "alphabet_soup").first);
  }
  EXPECT_GT(max_x - min_x, 0.015);  // jittered, not pinned
  EXPECT_GE(shuffled_slots.size(), 4u);
  auto lng = Env::make("long", 0, 0);  // soup and tomato sauce: slots 0 and 1
  for (int init : {0, 7}) {
    lng->reset(init);
    EXPECT_EQ(slot_of(*lng, "alphabet_soup").first, 0);
    EXPECT_EQ(slot_of(*lng, "tomato_sauce").first, 1);
  }
}
