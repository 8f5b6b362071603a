#pragma once
// Episode preprocessing: the OpenVLA no-op filter, resizing, the seeded train/validation split of episodes,
// and per-dimension statistics of state and action.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "data/episode.h"
#include "data/image.h"

namespace rynn::data {

// OpenVLA's rule: step t is dropped when ||a_t[:6]|| < threshold and its gripper command a_t[6] equals that
// of the last kept step (the first step: when ||a_0[:6]|| < threshold). Every per-frame array is filtered.
Episode no_op_filter(const Episode& e, double threshold = 1e-4);
// Both cameras to h x w (area averaging when shrinking).
Episode resize(const Episode& e, int h, int w);
// The front camera cropped to `box` (the wrist view is kept whole), then both resized to h x w: the frames a
// run with data.crop trains on. A whole box is resize alone.
Episode crop_resize(const Episode& e, const CropBox& box, int h, int w);
// One upright H x W x 3 frame the same way (what a policy sees of a live camera frame).
std::vector<uint8_t> crop_resize_frame(const std::vector<uint8_t>& img, int H, int W, const CropBox& box, int h, int w);
// [top, left, height, width] (what a tokenizer's vq_train.json records as front_crop).
nlohmann::json crop_to_json(const CropBox& box);

struct Split {
  std::vector<int64_t> train, val;  // episode indices, each sorted
  uint64_t seed = 0;
};
// Shuffles 0..n-1 with rynn::Rng(seed) and puts round(val_fraction * n) episodes (at least 1 when n >= 2) in val.
Split split_episodes(int64_t n, uint64_t seed, double val_fraction = 0.1);
nlohmann::json split_to_json(const Split& s);
Split split_from_json(const nlohmann::json& j, const std::string& where);

struct DimStats {
  std::vector<double> mean, std, min, max, q01, q99;  // per dimension
  int64_t count = 0;                                  // frames
};
// Over all frames of all episodes; q01/q99 are the 1st/99th percentiles (linear interpolation).
DimStats action_stats(const std::vector<Episode>& eps);
DimStats state_stats(const std::vector<Episode>& eps);
// (frames, dim) row-major input.
DimStats compute_stats(const std::vector<float>& x, int dim);
nlohmann::json stats_to_json(const DimStats& s);

}  // namespace rynn::data
