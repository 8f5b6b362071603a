#include "eval/rollout_video.h"

#include <algorithm>

#include "eval/overlay.h"

namespace rynn::eval {

void RolloutVideo::add(const sim::Observation& obs) {
  if (obs.front.empty()) return;
  sim::Observation o;
  o.height = obs.height;
  o.width = obs.width;
  o.front = obs.front;
  o.wrist = obs.wrist;
  obs_.push_back(std::move(o));
}

void RolloutVideo::finish(bool success, bool diverged, int length) {
  if (obs_.empty()) return;
  const int panel = std::max(obs_[0].height, 192);
  const std::string outcome = success    ? "SUCCESS at step " + std::to_string(length)
                              : diverged ? "FAIL (diverged) at step " + std::to_string(length)
                                         : "FAIL (timeout) at step " + std::to_string(length);
  const cv::Scalar colour = success ? cv::Scalar(80, 220, 80) : cv::Scalar(80, 80, 240);  // BGR
  std::vector<cv::Mat> frames;
  for (size_t t = 0; t < obs_.size(); ++t) {
    const auto& o = obs_[t];
    cv::Mat front = rgb_to_mat(o.front.data(), o.height, o.width);
    cv::Mat wrist = o.wrist.empty() ? cv::Mat() : rgb_to_mat(o.wrist.data(), o.height, o.width);
    cv::Mat body = hstack_panels({front, wrist}, panel);
    const bool last = t + 1 == obs_.size();
    // Same line count on every frame (the outcome line is blank until the end): frames keep one size.
    std::vector<std::string> lines = {title_, "step " + std::to_string(t), last ? outcome : ""};
    frames.push_back(add_caption(body, lines, last ? colour : cv::Scalar(255, 255, 255)));
  }
  const int hold = static_cast<int>(fps_);
  for (int k = 0; k < hold; ++k) frames.push_back(frames.back());
  write_mp4_atomic(path_, frames, fps_);
}

}  // namespace rynn::eval
