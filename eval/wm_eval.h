#pragma once
// World-model evaluation (REFERENCE.md 5): on held-out episodes, start from the ground-truth frames at t = 0
// and roll the model out autoregressively with the ground-truth actions for `horizon` steps, feeding the
// generated frames back. Every predicted frame t+1 is compared with the ground truth (and, when given, with
// a reference such as the VQ-GAN reconstruction of the ground truth, whose own distance to the truth is
// reported too as the ceiling the model can reach). Metrics per frame, averaged over all frames of all
// episodes and views: PSNR (range 1, capped at kPsnrCap), SSIM, lpips_proxy; fvd_proxy between the sets of
// predicted and true clips (one clip per episode and view; needs >= 2 clips of >= 2 frames, else null).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rynn::eval {

// One camera image: (H, W, 3) uint8 RGB, top row first.
struct RgbFrame {
  int h = 0, w = 0;
  std::vector<uint8_t> rgb;
};

// A held-out episode as the WM harness takes it (the caller converts data::Episode).
struct WmEpisode {
  std::string name;
  std::vector<std::vector<RgbFrame>> frames;  // (T, V): frames[t][v], views in a fixed order (front, wrist)
  std::vector<std::vector<float>> actions;    // >= T-1 rows: actions[t] leads from frames[t] to frames[t+1]
};

class FramePredictor {
 public:
  virtual ~FramePredictor() = default;
  virtual void reset() {}  // called at the start of every episode
  // The next frame of every view given the current ones (same sizes and count) and one action.
  virtual std::vector<RgbFrame> predict(const std::vector<RgbFrame>& current_frames,
                                        const std::vector<float>& action) = 0;
};

// What the model is also compared against: a transform of each ground-truth frame set (e.g. VQ round trip).
class FrameReference {
 public:
  virtual ~FrameReference() = default;
  virtual std::vector<RgbFrame> reconstruct(const std::vector<RgbFrame>& truth) = 0;
};

struct WmMetrics {
  double psnr = 0, ssim = 0, lpips_proxy = 0;
  std::optional<double> fvd_proxy;  // empty when fewer than 2 clips or 2 frames
  int64_t frames = 0;               // compared frame pairs (all views)
  std::vector<double> psnr_per_step, ssim_per_step;  // (horizon): mean over episodes and views
};

struct WmEvalOptions {
  int horizon = 8;      // predicted steps per episode (shorter episodes use T-1)
  int max_episodes = 0; // 0 = all
  int videos = 0;       // write the first N episodes as mp4: predicted | truth (| reference), a row per view
  std::string video_dir;
  double video_fps = 5.0;
  bool progress = false;  // a progress bar with ETA on stderr, a tick per predicted frame
};

struct WmResult {
  int episodes = 0, horizon = 0, views = 0;
  WmMetrics vs_truth;                         // model rollout vs ground truth
  std::optional<WmMetrics> vs_reference;      // model rollout vs reference(truth)
  std::optional<WmMetrics> reference_vs_truth;
  std::vector<std::string> videos;
  double predict_s = 0;  // time inside FramePredictor::predict
};

// reference may be null. Frame counts, view counts and sizes are checked (rynn::Error naming the episode).
WmResult evaluate_world_model(const std::vector<WmEpisode>& episodes, FramePredictor& model,
                              FrameReference* reference = nullptr, const WmEvalOptions& opt = {});

}  // namespace rynn::eval
