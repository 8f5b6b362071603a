#pragma once
// The image tokenizer: the VQ-GAN of nn/vq wrapped behind tok::ImageTokenizer.
// A tokenizer directory holds vq.json (the VqGanConfig) and vq.safetensors (weights, Chameleon VQ names).
// Images are uint8 (H, W, 3) RGB, top row first; the network sees (N, 3, H, W) in [-1, 1].
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/tensor.h"
#include "nn/vq/vqgan.h"
#include "tokenizers/image_codes.h"

namespace rynn::tok {

nlohmann::json vq_config_to_json(const nn::vq::VqGanConfig& c);
nn::vq::VqGanConfig vq_config_from_json(const nlohmann::json& j, const std::string& source);

// uint8 (N, H, W, 3) images -> f32 (N, 3, H, W) in [-1, 1], and back (clamped, rounded).
Tensor images_to_tensor(const std::vector<ImageView>& images);
std::vector<uint8_t> tensor_to_image(const Tensor& x, int64_t n);  // image n of (N, 3, H, W) -> (H, W, 3)

class VqImageTokenizer : public ImageTokenizer {
 public:
  explicit VqImageTokenizer(std::shared_ptr<nn::vq::VqGan> model);
  // rynn::Error naming the directory when vq.json / vq.safetensors are missing or do not match.
  static std::shared_ptr<VqImageTokenizer> load(const std::string& dir);
  static void save(const std::string& dir, const nn::vq::VqGan& model);
  // Which tokenizer `dir` holds: FNV-1a 64 of vq.json's and vq.safetensors's bytes, 16 hex digits; "" when
  // either file is missing. Equal fingerprints give the same codes; a retrained or other tokenizer differs.
  static std::string fingerprint(const std::string& dir);

  int32_t image_height() const override;
  int32_t image_width() const override;
  int32_t grid_rows() const override;
  int32_t grid_cols() const override;
  int32_t codebook_size() const override;
  CodeGrid encode(const ImageView& image) const override;
  std::vector<uint8_t> decode(const CodeGrid& grid) const override;
  // Many images at once (one network pass per `batch` images).
  std::vector<CodeGrid> encode_batch(const std::vector<ImageView>& images, int64_t batch = 32) const;
  std::vector<std::vector<uint8_t>> decode_batch(const std::vector<CodeGrid>& grids, int64_t batch = 32) const;
  nn::vq::VqGan& model() const { return *model_; }

 private:
  std::shared_ptr<nn::vq::VqGan> model_;
  mutable std::mutex mu_;  // the network is not re-entrant (quantiser mode switch)
};

}  // namespace rynn::tok
