#pragma once
// Records one rollout for a video: front and wrist side by side, the instruction and step above, and the
// outcome ("SUCCESS at step 87" / "FAIL (timeout) at step 220") on the last frame, held for one second.
#include <string>
#include <vector>

#include "sim/observation.h"

namespace rynn::eval {

class RolloutVideo {
 public:
  RolloutVideo(std::string path, std::string title, double fps = 20.0) : path_(std::move(path)), title_(std::move(title)), fps_(fps) {}
  void add(const sim::Observation& obs);  // keeps the raw images (small); frames are drawn in finish()
  // Writes the mp4 (eval/overlay.h, atomic). Nothing is written when no frame carried images.
  void finish(bool success, bool diverged, int length);
  int frames() const { return static_cast<int>(obs_.size()); }

 private:
  std::string path_, title_;
  double fps_;
  std::vector<sim::Observation> obs_;
};

}  // namespace rynn::eval
