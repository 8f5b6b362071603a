// The gripper command a policy gives (train/model_policy.h): snapped to the levels the demos use, or LIBERO's
// binary -1 / +1. rynn's drawer expert approaches the handle half open (0); by sign alone that step becomes
// open or closed at random (the Goal task 0 run of docs/RESULTS.md, 2026-12-19).
#include <gtest/gtest.h>

#include "train/model_policy.h"

using namespace rynn;

namespace {

data::Episode episode(std::vector<float> gripper, int action_dim = 7) {
  data::Episode e;
  e.action_dim = action_dim;
  e.length = (int64_t)gripper.size();
  for (float g : gripper) {
    for (int d = 0; d + 1 < action_dim; ++d) e.actions.push_back(0.1f * d);
    e.actions.push_back(g);
  }
  return e;
}

}  // namespace

TEST(Gripper, LevelsAreTheDistinctCommandsOfTheChosenEpisodes) {
  std::vector<data::Episode> eps{episode({0, 0, 1, 1, -1}), episode({-1, -1, 1}), episode({0.5f, 0.25f})};
  EXPECT_EQ(train::gripper_levels(eps, {0, 1}), (std::vector<float>{-1, 0, 1}));
  EXPECT_EQ(train::gripper_levels(eps, {1}), (std::vector<float>{-1, 1}));
  EXPECT_EQ(train::gripper_levels(eps, {1, 2}), (std::vector<float>{-1, 0.25f, 0.5f, 1}));
  // A continuous gripper (more than 8 values) or an arm without one (6-D SO100 joints): no levels.
  std::vector<float> smooth;
  for (int i = 0; i < 20; ++i) smooth.push_back(-1 + 0.1f * i);
  eps.push_back(episode(smooth));
  EXPECT_TRUE(train::gripper_levels(eps, {0, 3}).empty());
  eps.push_back(episode({0, 1}, 6));
  EXPECT_TRUE(train::gripper_levels(eps, {4}).empty());
}

TEST(Gripper, SnapsToTheNearestLevelOrBySignWithoutLevels) {
  const std::vector<float> three{-1, 0, 1};
  EXPECT_EQ(train::snap_gripper(0.2f, three), 0.0f);
  EXPECT_EQ(train::snap_gripper(-0.3f, three), 0.0f);
  EXPECT_EQ(train::snap_gripper(0.7f, three), 1.0f);
  EXPECT_EQ(train::snap_gripper(-0.6f, three), -1.0f);
  EXPECT_EQ(train::snap_gripper(5.0f, three), 1.0f);
  EXPECT_EQ(train::snap_gripper(0.5f, three), 0.0f);  // a tie goes to the lower level
  EXPECT_EQ(train::snap_gripper(0.2f, {}), 1.0f);
  EXPECT_EQ(train::snap_gripper(0.0f, {}), -1.0f);
  EXPECT_EQ(train::snap_gripper(-0.2f, {}), -1.0f);
  EXPECT_EQ(train::snap_gripper(0.9f, {-1, 1}), 1.0f);
}
