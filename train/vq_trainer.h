#pragma once
// `rynn tokenizer train`: trains the VQ-GAN image tokenizer on the frames (front and wrist) of a config's
// dataset: L1 + perceptual-feature loss + VQ loss (+ optional PatchGAN hinge loss), AdamW, a progress bar,
// validation (reconstruction PSNR, codebook usage) every vq.val_every steps, checkpoints with exact resume,
// and a tokenizer directory (vq.json, vq.safetensors, vq_train.json, recon.png) that runs point to.
#include <string>
#include <vector>

#include "data/episode.h"
#include "nn/vq/vqgan_config.h"
#include "tokenizers/image_codes.h"
#include "train/run_config.h"

namespace rynn::train {

struct VqTrainOptions {
  bool resume = false;
  bool quiet = false;
};

struct VqTrainResult {
  std::string dir;
  int64_t steps = 0;
  double val_psnr = 0;        // dB, mean over validation frames
  double val_detail_psnr = 0; // dB, over each frame's top decile of local contrast (edges, small objects)
  double codebook_usage = 0;  // fraction of codes used on the validation frames
  double seconds = 0;
};

nn::vq::VqGanConfig vq_model_config(const RunConfig& cfg);
// PSNR of rec (H, W, 3) u8 against orig over orig's top decile of local contrast (d of nn::vq::detail_weights:
// edges and small objects), where the plain PSNR is dominated by the flat table and wall.
double detail_psnr(const tok::ImageView& orig, const uint8_t* rec);
VqTrainResult train_vq(const RunConfig& cfg, const std::vector<data::Episode>& eps, const std::string& dir,
                       const VqTrainOptions& opt = {});

}  // namespace rynn::train
