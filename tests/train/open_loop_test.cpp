// Open-loop action error: alignment of the predicted chunk with the recorded actions, the history the
// predictor sees, and the normalised L1 against values computed here.
#include <gtest/gtest.h>

#include <cmath>

#include "train/open_loop.h"

namespace {

using namespace rynn;

constexpr int kD = 7;

// T steps, 2x2 frames, state[0] = t (so a predictor knows where it is), actions a[t][d] = sin(t + 0.7 d),
// gripper +1 on steps 3..7, -1 elsewhere.
data::Episode episode(int64_t T) {
  data::Episode e;
  e.instruction = "pick";
  e.length = T;
  e.height = e.width = 2;
  e.front.assign(T * 12, 0);
  e.wrist.assign(T * 12, 0);
  e.state.assign(T * 8, 0.0f);
  e.actions.resize(T * kD);
  for (int64_t t = 0; t < T; ++t) {
    e.state[t * 8] = (float)t;
    e.front[t * 12] = (uint8_t)t;
    for (int d = 0; d < kD - 1; ++d) e.actions[t * kD + d] = (float)std::sin(t + 0.7 * d);
    e.actions[t * kD + 6] = (t >= 3 && t <= 7) ? 1.0f : -1.0f;
  }
  return e;
}

tok::BinTokenizer bins() {
  tok::BinStats s;
  s.name = "action";
  s.lo.assign(kD, -1.0);
  s.hi.assign(kD, 1.0);
  s.lo[0] = -2.0;  // a non-identity normalisation on dim 0: u = (x + 2) / 3 * 2 - 1
  s.hi[0] = 1.0;
  return tok::BinTokenizer(s);
}

// Returns actions t + shift .. t + shift + K - 1 of e (clamped at the end), t read from the last state.
std::function<train::ChunkPredictor(const data::Episode&)> oracle(int64_t K, int64_t shift) {
  return [K, shift](const data::Episode& e) -> train::ChunkPredictor {
    return [&e, K, shift](const sim::Observation& o) {
      const int64_t t = (int64_t)o.state[0];
      std::vector<std::vector<float>> c;
      for (int64_t k = 0; k < K; ++k) {
        const int64_t u = std::min(e.length - 1, t + shift + k);
        c.emplace_back(e.actions.begin() + u * kD, e.actions.begin() + (u + 1) * kD);
      }
      return c;
    };
  };
}

TEST(OpenLoop, TheRecordedChunkHasNoErrorAndAShiftedOneHas) {
  std::vector<data::Episode> eps{episode(12), episode(9)};
  train::OpenLoopOptions o;
  o.chunk = 4;
  o.history = 2;
  o.stride = 3;
  auto b = bins();
  auto s = train::open_loop_error(eps, {0, 1}, b, o, oracle(4, 0));
  // t in {0, 3, 6} (t + 4 <= 12: 0..8) for episode 0 and {0, 3} (t + 4 <= 9: 0..5) for episode 1.
  EXPECT_EQ(s.chunks, 5);
  EXPECT_NEAR(s.l1, 0.0, 1e-12);
  EXPECT_NEAR(s.gripper_agree, 1.0, 1e-12);
  auto off = train::open_loop_error(eps, {0, 1}, b, o, oracle(4, 1));
  EXPECT_GT(off.l1, 0.05);
  EXPECT_LT(off.gripper_agree, 1.0);
}

TEST(OpenLoop, ZeroActionsGiveTheMeanNormalisedDistanceToZero) {
  std::vector<data::Episode> eps{episode(10)};
  train::OpenLoopOptions o;
  o.chunk = 3;
  o.history = 1;
  o.stride = 4;  // t = 0, 4 (t + 3 <= 10: 0..7)
  auto b = bins();
  auto zero = [](const data::Episode&) -> train::ChunkPredictor {
    return [](const sim::Observation&) { return std::vector<std::vector<float>>(3, std::vector<float>(kD, 0.0f)); };
  };
  auto s = train::open_loop_error(eps, {0}, b, o, zero);
  ASSERT_EQ(s.chunks, 2);
  const auto& e = eps[0];
  std::vector<double> want(kD, 0.0);
  double first = 0, agree = 0;
  for (int64_t t : {0, 4})
    for (int64_t k = 0; k < 3; ++k)
      for (int d = 0; d < kD; ++d) {
        const double x = e.actions[(t + k) * kD + d];
        const double u = d == 0 ? (x + 2.0) / 3.0 * 2.0 - 1.0 : x;  // the statistics above
        const double u0 = d == 0 ? 2.0 / 3.0 * 2.0 - 1.0 : 0.0;   // normalised 0
        want[d] += std::abs(u - u0) / 6.0;
        if (k == 0) first += std::abs(u - u0) / (2.0 * kD);
        if (d == 6) agree += (x > 0) == false;
      }
  double mean = 0;
  for (int d = 0; d < kD; ++d) {
    EXPECT_NEAR(s.l1_per_dim[d], want[d], 1e-5) << "dim " << d;
    mean += want[d] / kD;
  }
  EXPECT_NEAR(s.l1, mean, 1e-5);
  EXPECT_NEAR(s.l1_first, first, 1e-5);
  EXPECT_NEAR(s.gripper_agree, agree / 6.0, 1e-12);
}

// Drawer demos use three gripper commands (-1 open, 0 half open, +1 closed): a half-open prediction where the demo
// is open agrees by sign (both <= 0) but is another command, so with the levels given it must count as wrong.
TEST(OpenLoop, GripperAgreementComparesTheSnappedCommandsNotTheirSigns) {
  std::vector<data::Episode> eps{episode(10)};  // gripper -1 on t 0..2 and 8..9, +1 on 3..7
  train::OpenLoopOptions o;
  o.chunk = 1;
  o.history = 1;
  o.stride = 1;  // t = 0..9, one action each
  auto b = bins();
  auto half_open = [](const data::Episode&) -> train::ChunkPredictor {
    return [](const sim::Observation&) { return std::vector<std::vector<float>>(1, std::vector<float>(kD, 0.0f)); };
  };
  auto by_sign = train::open_loop_error(eps, {0}, b, o, half_open);
  ASSERT_EQ(by_sign.chunks, 10);
  EXPECT_NEAR(by_sign.gripper_agree, 5.0 / 10.0, 1e-12);  // 0 reads as "open" by sign: right on the 5 open steps
  o.gripper_levels = {-1.0f, 0.0f, 1.0f};
  EXPECT_NEAR(train::open_loop_error(eps, {0}, b, o, half_open).gripper_agree, 0.0, 1e-12);
  // 0.4 snaps to 0 as well; 0.6 snaps to +1 and matches the 5 closed steps.
  auto at = [](float g) {
    return [g](const data::Episode&) -> train::ChunkPredictor {
      return [g](const sim::Observation&) {
        std::vector<std::vector<float>> c(1, std::vector<float>(kD, 0.0f));
        c[0][6] = g;
        return c;
      };
    };
  };
  EXPECT_NEAR(train::open_loop_error(eps, {0}, b, o, at(0.4f)).gripper_agree, 0.0, 1e-12);
  EXPECT_NEAR(train::open_loop_error(eps, {0}, b, o, at(0.6f)).gripper_agree, 5.0 / 10.0, 1e-12);
  EXPECT_NEAR(train::open_loop_error(eps, {0}, b, o, oracle(1, 0)).gripper_agree, 1.0, 1e-12);
}

TEST(OpenLoop, APredictorSeesTheHistoryInOrderEndingAtT) {
  std::vector<data::Episode> eps{episode(8)};
  train::OpenLoopOptions o;
  o.chunk = 2;
  o.history = 3;
  o.stride = 2;  // t = 0, 2, 4, 6
  auto b = bins();
  std::vector<std::vector<int>> seen;
  auto make = [&](const data::Episode&) -> train::ChunkPredictor {
    seen.emplace_back();
    auto* mine = &seen.back();
    return [mine](const sim::Observation& obs) {
      mine->push_back((int)obs.state[0]);
      EXPECT_EQ((int)obs.front[0], (int)obs.state[0]);  // frame and state of the same step
      EXPECT_TRUE(obs.wrist.empty());                    // wrist = false
      return std::vector<std::vector<float>>(2, std::vector<float>(kD, 0.0f));
    };
  };
  seen.reserve(8);
  o.wrist = false;
  train::open_loop_error(eps, {0}, b, o, make);
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], (std::vector<int>{0}));
  EXPECT_EQ(seen[1], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(seen[2], (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(seen[3], (std::vector<int>{4, 5, 6}));
}

TEST(OpenLoop, UntilComparesOnlyTheChunksThatStartBeforeIt) {
  std::vector<data::Episode> eps{episode(20), episode(6)};
  train::OpenLoopOptions o;
  o.chunk = 3;
  o.history = 1;
  o.stride = 2;
  o.until = 7;  // t = 0, 2, 4, 6 of episode 0; t = 0, 2 of episode 1 (t + 3 <= 6)
  auto b = bins();
  std::vector<int> starts;
  auto make = [&](const data::Episode&) -> train::ChunkPredictor {
    return [&starts](const sim::Observation& obs) {
      starts.push_back((int)obs.state[0]);
      return std::vector<std::vector<float>>(3, std::vector<float>(kD, 0.0f));
    };
  };
  auto s = train::open_loop_error(eps, {0, 1}, b, o, make);
  EXPECT_EQ(starts, (std::vector<int>{0, 2, 4, 6, 0, 2}));
  EXPECT_EQ(s.chunks, 6);
  EXPECT_EQ(s.until, 7);
  // The error is that of the early chunks alone: zero prediction, so mean |normalised truth| over those steps.
  double want = 0;
  for (int t : {0, 2, 4, 6, 0, 2})
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < kD; ++d) want += std::abs(b.normalise(0.0f, d) - b.normalise(eps[0].actions[(t + k) * kD + d], d));
  EXPECT_NEAR(s.l1, want / (6.0 * 3 * kD), 1e-9);
  o.until = 0;  // every t again: 0..16 step 2 (9) + 0, 2 (2)
  starts.clear();
  EXPECT_EQ(train::open_loop_error(eps, {0, 1}, b, o, make).chunks, 11);
}

TEST(OpenLoop, AWrongChunkLengthIsAnError) {
  std::vector<data::Episode> eps{episode(6)};
  train::OpenLoopOptions o;
  o.chunk = 3;
  auto b = bins();
  auto s = [](const data::Episode&) -> train::ChunkPredictor {
    return [](const sim::Observation&) { return std::vector<std::vector<float>>(2, std::vector<float>(kD, 0.0f)); };
  };
  EXPECT_ANY_THROW(train::open_loop_error(eps, {0}, b, o, s));
}

TEST(OpenLoop, EpisodesAreSpreadOverInstructionsInTurn) {
  std::vector<data::Episode> eps(7);
  const char* ins[7] = {"a", "a", "a", "b", "a", "c", "b"};
  for (int i = 0; i < 7; ++i) eps[i].instruction = ins[i];
  const std::vector<int64_t> ids = {0, 1, 2, 3, 4, 5, 6};
  // Rounds: a b c (0 3 5), then a b (1 6), then a (2, 4).
  EXPECT_EQ(train::spread_over_instructions(eps, ids, 4), (std::vector<int64_t>{0, 3, 5, 1}));
  EXPECT_EQ(train::spread_over_instructions(eps, ids, 2), (std::vector<int64_t>{0, 3}));
  EXPECT_EQ(train::spread_over_instructions(eps, ids, 100), (std::vector<int64_t>{0, 3, 5, 1, 6, 2, 4}));
  EXPECT_TRUE(train::spread_over_instructions(eps, ids, 0).empty());
  // Only the ids given, in their order within an instruction.
  EXPECT_EQ(train::spread_over_instructions(eps, {4, 6, 2, 3}, 3), (std::vector<int64_t>{4, 6, 2}));
}

}  // namespace

// The median trajectory: with three reference episodes whose actions at each step are a, a + 0.1 and a + 0.5
// (dims 1-5), the median is a + 0.1, so on an episode recorded with a its error is 0.1 in those dims; on the
// middle episode itself it is 0. Dim 0 (normalised range 3 wide) and the gripper agree everywhere. A reference
// shorter than the compared chunk leaves the median of the others there.
TEST(OpenLoop, MedianTrajectoryIsTheObservationBlindFloor) {
  auto shifted = [](int64_t T, float by) {
    data::Episode e = episode(T);
    for (int64_t t = 0; t < T; ++t)
      for (int d = 1; d < kD - 1; ++d) e.actions[t * kD + d] += by;
    return e;
  };
  std::vector<data::Episode> eps{episode(10), shifted(10, 0.1f), shifted(10, 0.5f), shifted(4, 0.5f)};
  train::OpenLoopOptions o;
  o.chunk = 3;
  o.stride = 2;  // t = 0, 2, 4, 6
  auto b = bins();
  auto s = train::median_trajectory_error(eps, {0, 1, 2}, {0}, b, o);
  ASSERT_EQ(s.chunks, 4);
  // Normalised units equal raw ones in dims 1-5 (range [-1, 1]); clipping: sin + 0.5 can exceed 1, so compare
  // against the normalised values computed here.
  double want = 0;
  for (int64_t t : {0, 2, 4, 6})
    for (int64_t k = 0; k < 3; ++k)
      for (int d = 1; d < kD - 1; ++d) {
        const double x = eps[0].actions[(t + k) * kD + d];
        want += std::abs(b.normalise(x + 0.1f, d) - b.normalise(x, d));
      }
  want /= 4 * 3 * kD;
  EXPECT_NEAR(s.l1, want, 1e-5);
  EXPECT_GT(s.l1, 0.05);
  EXPECT_NEAR(s.gripper_agree, 1.0, 1e-12);
  EXPECT_NEAR(train::median_trajectory_error(eps, {0, 1, 2}, {1}, b, o).l1, 0.0, 1e-6);
  // Episode 3 (4 steps) joins the reference: for t < 4 the median of {a, a+0.1, a+0.5, a+0.5} is a + 0.3; later
  // steps have the three long episodes only (a + 0.1). Against episode 1 (a + 0.1): 0.2 at t < 4 where unclipped.
  auto with_short = train::median_trajectory_error(eps, {0, 1, 2, 3}, {1}, b, o);
  EXPECT_GT(with_short.l1, 0.0);
  double want1 = 0;
  for (int64_t t : {0, 2, 4, 6})
    for (int64_t k = 0; k < 3; ++k)
      if (t + k < 4)
        for (int d = 1; d < kD - 1; ++d) {
          const double x = eps[0].actions[(t + k) * kD + d];
          const double med = (b.normalise(x + 0.1f, d) + b.normalise(x + 0.5f, d)) / 2;
          want1 += std::abs(med - b.normalise(x + 0.1f, d));
        }
  EXPECT_NEAR(with_short.l1, want1 / (4 * 3 * kD), 1e-5);
  EXPECT_ANY_THROW(train::median_trajectory_error(eps, {}, {0}, b, o));
}
