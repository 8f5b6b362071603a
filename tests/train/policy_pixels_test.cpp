// What a policy encodes (train/model_policy.h policy_pixels): a live camera frame goes through data.crop and the
// resize exactly as train::load_episodes prepares the training frames, and an episode frame (the open-loop error
// feeds those) is used as it is, not cropped a second time.
#include <gtest/gtest.h>

#include "data/preprocess.h"
#include "train/model_policy.h"
#include "train/open_loop.h"

using namespace rynn;

namespace {

// One 16x16 step with a different value at every pixel and channel, wrist view included.
data::Episode camera_episode() {
  data::Episode e;
  e.length = 1;
  e.height = e.width = 16;
  e.state_dim = 8;
  e.state.assign(8, 0.0f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) {
        e.front.push_back(uint8_t(y * 15 + x * 3 + c));
        e.wrist.push_back(uint8_t(250 - y * 11 - x * 2 - c));
      }
  return e;
}

TEST(PolicyPixels, CameraFramesAreCroppedLikeTheEpisodesAndEpisodeFramesAreNotCroppedTwice) {
  train::RunConfig cfg;
  cfg.data.image_size = 8;
  cfg.data.crop = {0.25, 0.125, 0.5, 0.75};  // rows 4..11, columns 2..13 of 16
  cfg.sequence.wrist = true;
  const data::Episode raw = camera_episode();
  const data::Episode prepared = data::crop_resize(raw, cfg.data.crop, 8, 8);  // what training reads

  // Live camera frame (16x16): cropped and resized to the episode's frame.
  const train::PolicyPixels live = train::policy_pixels(cfg, train::observation_at(raw, 0, true), false);
  EXPECT_EQ(live.front, prepared.front);
  EXPECT_EQ(live.wrist, prepared.wrist);
  // Episode frame (8x8, prepared): as it is.
  const train::PolicyPixels ep = train::policy_pixels(cfg, train::observation_at(prepared, 0, true), true);
  EXPECT_EQ(ep.front, prepared.front);
  EXPECT_EQ(ep.wrist, prepared.wrist);
  // Treated as a camera frame, the prepared frame would be cropped again: other pixels.
  EXPECT_NE(train::policy_pixels(cfg, train::observation_at(prepared, 0, true), false).front, prepared.front);
  // Without a crop the two paths agree on prepared frames, and no wrist view is given when the run has none.
  cfg.data.crop = {};
  cfg.sequence.wrist = false;
  const data::Episode plain = data::crop_resize(raw, {}, 8, 8);
  const train::PolicyPixels p = train::policy_pixels(cfg, train::observation_at(plain, 0, false), false);
  EXPECT_EQ(p.front, plain.front);
  EXPECT_TRUE(p.wrist.empty());
  EXPECT_EQ(train::policy_pixels(cfg, train::observation_at(raw, 0, false), false).front, plain.front);
}

}  // namespace
