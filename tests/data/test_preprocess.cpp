// No-op filter, crop, resize, split, statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "data/image.h"
#include "data/preprocess.h"

namespace rynn::data {
namespace {

Episode with_actions(const std::vector<std::vector<float>>& acts) {
  Episode e;
  e.length = int64_t(acts.size());
  e.height = e.width = 2;
  for (size_t t = 0; t < acts.size(); ++t) {
    e.actions.insert(e.actions.end(), acts[t].begin(), acts[t].end());
    for (int k = 0; k < 8; ++k) e.state.push_back(float(t * 10 + k));
    for (int p = 0; p < 12; ++p) e.front.push_back(uint8_t(t));
    for (int p = 0; p < 12; ++p) e.wrist.push_back(uint8_t(100 + t));
  }
  return e;
}

TEST(Preprocess, NoOpFilterFollowsOpenVlaRule) {
  const float z = 0, tiny = 3e-5f;  // ||(tiny,tiny,tiny,0,0,0)|| = 5.2e-5 < 1e-4
  Episode e = with_actions({
      {z, z, z, z, z, z, -1},          // 0: first step, zero motion -> dropped
      {0.1f, z, z, z, z, z, -1},       // 1: kept
      {tiny, tiny, tiny, z, z, z, -1}, // 2: small, same gripper as last kept -> dropped
      {z, z, z, z, z, z, 1},           // 3: small but gripper changes -> kept
      {z, z, z, z, z, z, 1},           // 4: dropped
      {6e-5f, 6e-5f, z, z, z, z, 1},   // 5: norm 8.5e-5 -> dropped
      {2e-4f, z, z, z, z, z, 1},       // 6: above the threshold -> kept
      {z, z, z, z, z, z, -1},          // 7: gripper changes -> kept
  });
  Episode f = no_op_filter(e);
  ASSERT_EQ(f.length, 4);
  const std::vector<int> kept = {1, 3, 6, 7};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(f.state[i * 8], float(kept[i] * 10));
    EXPECT_EQ(f.front[i * 12], kept[i]);
    EXPECT_EQ(f.wrist[i * 12 + 11], 100 + kept[i]);
    EXPECT_EQ(f.actions[i * 7 + 6], e.actions[kept[i] * 7 + 6]);
  }
}

TEST(Preprocess, SplitIsSeededDisjointAndNinetyTen) {
  Split a = split_episodes(50, 7), b = split_episodes(50, 7), c = split_episodes(50, 8);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.val, b.val);
  EXPECT_NE(a.val, c.val);
  EXPECT_EQ(a.val.size(), 5u);
  EXPECT_EQ(a.train.size(), 45u);
  std::vector<int64_t> all = a.train;
  all.insert(all.end(), a.val.begin(), a.val.end());
  std::sort(all.begin(), all.end());
  for (int64_t i = 0; i < 50; ++i) EXPECT_EQ(all[i], i);
  EXPECT_EQ(split_episodes(3, 1).val.size(), 1u);  // at least one validation episode
  Split r = split_from_json(split_to_json(a), "split.json");
  EXPECT_EQ(r.train, a.train);
  EXPECT_EQ(r.val, a.val);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_THROW(split_from_json(nlohmann::json{{"train", 1}}, "split.json"), rynn::Error);
}

TEST(Preprocess, StatisticsPerDimension) {
  // dim 0: 1..100, dim 1: constant 5
  std::vector<float> x;
  for (int i = 1; i <= 100; ++i) {
    x.push_back(float(i));
    x.push_back(5);
  }
  DimStats s = compute_stats(x, 2);
  EXPECT_EQ(s.count, 100);
  EXPECT_DOUBLE_EQ(s.mean[0], 50.5);
  EXPECT_NEAR(s.std[0], std::sqrt((100.0 * 100 - 1) / 12), 1e-9);
  EXPECT_EQ(s.min[0], 1);
  EXPECT_EQ(s.max[0], 100);
  EXPECT_NEAR(s.q01[0], 1.99, 1e-9);   // numpy.quantile(1..100, 0.01)
  EXPECT_NEAR(s.q99[0], 99.01, 1e-9);
  EXPECT_EQ(s.std[1], 0);
  EXPECT_EQ(s.mean[1], 5);
  Episode a = with_actions({{1, 2, 3, 4, 5, 6, 7}}), b = with_actions({{3, 2, 1, 0, 0, 0, -1}, {5, 2, 1, 0, 0, 0, -1}});
  DimStats as = action_stats({a, b});
  EXPECT_DOUBLE_EQ(as.mean[0], 3);
  EXPECT_DOUBLE_EQ(as.mean[6], 5.0 / 3);
  EXPECT_EQ(as.min[6], -1);
  EXPECT_EQ(as.max[3], 4);
  DimStats ss = state_stats({a, b});
  EXPECT_DOUBLE_EQ(ss.mean[0], 10.0 / 3);
}

TEST(Preprocess, RotateAndResize) {
  // 1 frame 2x3: rotate180 maps (y,x) -> (H-1-y, W-1-x).
  std::vector<uint8_t> f;
  for (int p = 0; p < 6; ++p)
    for (int c = 0; c < 3; ++c) f.push_back(uint8_t(p * 10 + c));
  auto r = f;
  rotate180(&r, 1, 2, 3);
  EXPECT_EQ(r[0], 50);
  EXPECT_EQ(r[2], 52);
  EXPECT_EQ(r[3 * 5], 0);
  rotate180(&r, 1, 2, 3);
  EXPECT_EQ(r, f);
  // 4x4 -> 2x2 by area averaging: each output pixel is the mean of a 2x2 block.
  std::vector<uint8_t> big(4 * 4 * 3);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 3; ++c) big[(y * 4 + x) * 3 + c] = uint8_t((y / 2) * 100 + (x / 2) * 40 + (x % 2) * 2);
  Episode e;
  e.length = 1;
  e.height = e.width = 4;
  e.front = big;
  e.wrist = big;
  Episode s = resize(e, 2, 2);
  ASSERT_EQ(s.front.size(), 12u);
  EXPECT_EQ(s.front[0], 1);
  EXPECT_EQ(s.front[3], 41);
  EXPECT_EQ(s.front[6], 101);
  EXPECT_EQ(s.front[9], 141);
  EXPECT_EQ(s.height, 2);
}

// A crop box is in fractions of the upright frame; in pixels it rounds its edges, so the same box keeps the same
// view at 128 and at 256 px. Out-of-frame and empty boxes are errors naming the box.
TEST(Preprocess, CropPixelsRoundTheEdgesAndRefuseBoxesOutsideTheFrame) {
  const CropBox b{0.06, 0.14, 0.7, 0.7};
  const PixelBox p = crop_pixels(b, 128, 128);
  EXPECT_EQ(p.y, 8);   // round(7.68)
  EXPECT_EQ(p.x, 18);  // round(17.92)
  EXPECT_EQ(p.h, 97 - 8);   // round(0.76 * 128) = 97
  EXPECT_EQ(p.w, 108 - 18); // round(0.84 * 128) = 108 (107.52)
  const PixelBox q = crop_pixels(b, 256, 256);
  EXPECT_EQ(q.y, 15);
  EXPECT_EQ(q.h, 195 - 15);
  const PixelBox whole = crop_pixels({}, 5, 7);
  EXPECT_EQ(whole.y, 0);
  EXPECT_EQ(whole.h, 5);
  EXPECT_EQ(whole.w, 7);
  auto error = [](const CropBox& c, int H) {
    try {
      crop_pixels(c, H, H);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error({0.5, 0, 0.6, 1}, 64).find("must lie inside the frame"), std::string::npos);
  EXPECT_NE(error({0, 0.2, 1, 0.9}, 64).find("must lie inside the frame"), std::string::npos);
  EXPECT_NE(error({0, 0, 0.001, 1}, 64).find("keeps no pixel"), std::string::npos) << error({0, 0, 0.001, 1}, 64);
  EXPECT_EQ(error({0.5, 0.5, 0.5, 0.5}, 64), "(no error)");
}

// The front camera is cropped, then both views are resized; a live frame (what the policy sees) goes through the
// same steps and gives the same bytes as the episode's frame.
TEST(Preprocess, CropResizeCutsTheFrontViewOnlyAndEqualsTheLiveFramePath) {
  const int H = 8, W = 8;
  Episode e;
  e.length = 2;
  e.height = H;
  e.width = W;
  for (int t = 0; t < 2; ++t)
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int c = 0; c < 3; ++c) {
          e.front.push_back(uint8_t(t * 100 + y * 10 + x + c));
          e.wrist.push_back(uint8_t(200 - y * 10 - x));
        }
  const CropBox box{0.25, 0.5, 0.5, 0.5};  // rows 2..5, columns 4..7
  const auto cut = crop_frames(e.front, 2, H, W, box);
  ASSERT_EQ(cut.size(), 2u * 4 * 4 * 3);
  EXPECT_EQ(cut[0], 24);                        // t 0, (y 2, x 4), channel 0
  EXPECT_EQ(cut[(3 * 4 + 3) * 3 + 2], 57 + 2);  // t 0, last pixel (y 5, x 7), channel 2
  EXPECT_EQ(cut[4 * 4 * 3], 124);               // t 1 starts at (2, 4) again
  // 4x4 crop -> 2x2: the means of 2x2 blocks of the crop; the wrist view is the whole frame resized.
  Episode r = crop_resize(e, box, 2, 2);
  ASSERT_EQ(r.front.size(), 2u * 2 * 2 * 3);
  EXPECT_EQ(r.height, 2);
  EXPECT_EQ(r.front[0], 30);          // (y 2..3, x 4..5): mean of 24, 25, 34, 35 = 29.5, the half rounded up
  EXPECT_EQ(r.front[3], 32);          // (y 2..3, x 6..7): mean 31.5
  EXPECT_EQ(r.front[6], 50);          // (y 4..5, x 4..5): mean 49.5
  Episode w = resize(e, 2, 2);
  EXPECT_EQ(r.wrist, w.wrist);
  EXPECT_NE(r.front, w.front);
  // The live path, frame by frame.
  for (int t = 0; t < 2; ++t) {
    std::vector<uint8_t> frame(e.front.begin() + t * H * W * 3, e.front.begin() + (t + 1) * H * W * 3);
    const auto live = crop_resize_frame(frame, H, W, box, 2, 2);
    EXPECT_EQ(live, std::vector<uint8_t>(r.front.begin() + t * 12, r.front.begin() + (t + 1) * 12)) << "t " << t;
  }
  // A whole box is the plain resize.
  EXPECT_EQ(crop_resize(e, {}, 2, 2).front, w.front);
}

}  // namespace
}  // namespace rynn::data
