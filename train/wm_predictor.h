#pragma once
// A trained run as a world model: given the current front (and wrist) frames and an action, generates the next
// frames. The WM prompt and the current frames are encoded; the next image blocks keep their fixed structure
// (img_start, row breaks, img_end) and every code is decoded greedily (argmax over the image-code ids) with a KV
// cache, then the VQ-GAN decodes the codes to pixels.
#include <cstdint>
#include <vector>

#include "train/trainer.h"

namespace rynn::train {

class ModelFramePredictor {
 public:
  explicit ModelFramePredictor(const LoadedRun& run) : run_(run) {}
  // frames: front (and wrist when the run uses it), each (S, S, 3) uint8 at data.image_size.
  std::vector<std::vector<uint8_t>> predict(const std::vector<std::vector<uint8_t>>& frames, const std::vector<float>& action);
  // The VQ round trip of a frame (the ceiling a token-level world model can reach).
  std::vector<uint8_t> reconstruct(const std::vector<uint8_t>& frame) const;
  double seconds() const { return seconds_; }

 private:
  const LoadedRun& run_;
  double seconds_ = 0;
};

}  // namespace rynn::train
