#include "tokenizers/vq_image_tokenizer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/autograd.h"
#include "core/check.h"
#include "core/rng.h"
#include "core/safetensors.h"

namespace rynn::tok {

namespace fs = std::filesystem;

nlohmann::json vq_config_to_json(const nn::vq::VqGanConfig& c) {
  return {{"format", "rynn.vqgan"},   {"version", 1},           {"in_channels", c.in_channels},
          {"resolution", c.resolution}, {"channels", c.channels}, {"channel_mult", c.channel_mult},
          {"res_blocks", c.res_blocks}, {"attention", c.attention}, {"z_channels", c.z_channels},
          {"codebook", c.codebook},     {"code_dim", c.code_dim}, {"groups", c.groups},
          {"beta", c.beta},             {"l2_codes", c.l2_codes}, {"ema", c.ema},
          {"ema_decay", c.ema_decay},   {"restart_dead_codes", c.restart_dead_codes}, {"dead_after", c.dead_after}};
}

nn::vq::VqGanConfig vq_config_from_json(const nlohmann::json& j, const std::string& src) {
  nn::vq::VqGanConfig c;
  try {
    if (j.value("format", std::string()) != "rynn.vqgan") throw_error(src, ": format: not a rynn.vqgan config");
    c.in_channels = j.at("in_channels").get<int64_t>();
    c.resolution = j.at("resolution").get<int64_t>();
    c.channels = j.at("channels").get<int64_t>();
    c.channel_mult = j.at("channel_mult").get<std::vector<int64_t>>();
    c.res_blocks = j.at("res_blocks").get<int64_t>();
    c.attention = j.at("attention").get<bool>();
    c.z_channels = j.at("z_channels").get<int64_t>();
    c.codebook = j.at("codebook").get<int64_t>();
    c.code_dim = j.at("code_dim").get<int64_t>();
    c.groups = j.at("groups").get<int64_t>();
    c.beta = j.at("beta").get<float>();
    c.l2_codes = j.at("l2_codes").get<bool>();
    c.ema = j.at("ema").get<bool>();
    c.ema_decay = j.at("ema_decay").get<float>();
    c.restart_dead_codes = j.at("restart_dead_codes").get<bool>();
    c.dead_after = j.at("dead_after").get<int64_t>();
  } catch (const nlohmann::json::exception& e) {
    throw_error(src, ": ", e.what());
  }
  if (c.channel_mult.empty() || c.resolution % c.downsample() != 0 || c.codebook < 2)
    throw_error(src, ": inconsistent VQ-GAN dimensions");
  return c;
}

Tensor images_to_tensor(const std::vector<ImageView>& images) {
  RYNN_CHECK(!images.empty()) << "images_to_tensor: no images";
  const int64_t N = images.size(), H = images[0].height, W = images[0].width;
  Tensor t = Tensor::empty({N, 3, H, W});
  float* p = t.data();
  for (int64_t n = 0; n < N; ++n) {
    RYNN_CHECK(images[n].height == H && images[n].width == W && images[n].channels == 3) << "images differ in size";
    const uint8_t* s = images[n].pixels;
    for (int64_t y = 0; y < H; ++y)
      for (int64_t x = 0; x < W; ++x)
        for (int64_t c = 0; c < 3; ++c) p[((n * 3 + c) * H + y) * W + x] = s[(y * W + x) * 3 + c] / 127.5f - 1.0f;
  }
  return t;
}

std::vector<uint8_t> tensor_to_image(const Tensor& xin, int64_t n) {
  Tensor x = xin.contiguous();
  const int64_t H = x.size(2), W = x.size(3);
  std::vector<uint8_t> out(H * W * 3);
  const float* p = x.data();
  for (int64_t y = 0; y < H; ++y)
    for (int64_t xx = 0; xx < W; ++xx)
      for (int64_t c = 0; c < 3; ++c) {
        float v = (p[((n * 3 + c) * H + y) * W + xx] + 1.0f) * 127.5f;
        out[(y * W + xx) * 3 + c] = (uint8_t)std::lround(std::clamp(v, 0.0f, 255.0f));
      }
  return out;
}

VqImageTokenizer::VqImageTokenizer(std::shared_ptr<nn::vq::VqGan> model) : model_(std::move(model)) { model_->eval(); }

std::shared_ptr<VqImageTokenizer> VqImageTokenizer::load(const std::string& dir) {
  fs::path cj = fs::path(dir) / "vq.json", wj = fs::path(dir) / "vq.safetensors";
  std::ifstream in(cj);
  if (!in) throw_error(cj.string(), ": missing (train the image tokenizer with `rynn tokenizer train CONFIG`)");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {
    throw_error(cj.string(), ": not valid JSON (", e.what(), ")");
  }
  auto cfg = vq_config_from_json(j, cj.string());
  Rng rng(0);
  auto model = std::make_shared<nn::vq::VqGan>(cfg, rng);
  model->load_state_dict(load_safetensors(wj.string()), true, wj.string());
  return std::make_shared<VqImageTokenizer>(model);
}

std::string VqImageTokenizer::fingerprint(const std::string& dir) {
  uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 offset basis
  for (const char* name : {"vq.json", "vq.safetensors"}) {
    std::ifstream in(fs::path(dir) / name, std::ios::binary);
    if (!in) return "";
    std::vector<char> buf(1 << 16);
    while (in.read(buf.data(), (std::streamsize)buf.size()) || in.gcount() > 0) {
      for (std::streamsize i = 0; i < in.gcount(); ++i) {
        h ^= (uint8_t)buf[(size_t)i];
        h *= 1099511628211ULL;  // FNV-1a 64 prime
      }
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  return hex;
}

void VqImageTokenizer::save(const std::string& dir, const nn::vq::VqGan& model) {
  fs::create_directories(dir);
  save_safetensors((fs::path(dir) / "vq.safetensors").string(), model.state_dict(), {{"format", "rynn.vqgan"}});
  write_file_atomic((fs::path(dir) / "vq.json").string(), vq_config_to_json(model.config()).dump(2) + "\n");
}

int32_t VqImageTokenizer::image_height() const { return (int32_t)model_->config().resolution; }
int32_t VqImageTokenizer::image_width() const { return (int32_t)model_->config().resolution; }
int32_t VqImageTokenizer::grid_rows() const { return (int32_t)model_->config().grid(); }
int32_t VqImageTokenizer::grid_cols() const { return (int32_t)model_->config().grid(); }
int32_t VqImageTokenizer::codebook_size() const { return (int32_t)model_->config().codebook; }

std::vector<CodeGrid> VqImageTokenizer::encode_batch(const std::vector<ImageView>& images, int64_t batch) const {
  for (size_t i = 0; i < images.size(); ++i) check_image(images[i], "image " + std::to_string(i));
  std::vector<CodeGrid> out;
  std::lock_guard<std::mutex> g(mu_);
  NoGradGuard ng;
  Rng rng(0);
  const int32_t gr = grid_rows(), gc = grid_cols();
  for (size_t s = 0; s < images.size(); s += batch) {
    std::vector<ImageView> part(images.begin() + s, images.begin() + std::min(images.size(), s + batch));
    Tensor idx = model_->encode(images_to_tensor(part), rng).contiguous();
    const int64_t* p = idx.data_i64();
    for (size_t n = 0; n < part.size(); ++n) {
      CodeGrid cg{gr, gc, std::vector<int32_t>(p + n * gr * gc, p + (n + 1) * gr * gc)};
      out.push_back(std::move(cg));
    }
  }
  return out;
}

CodeGrid VqImageTokenizer::encode(const ImageView& image) const { return encode_batch({image}, 1)[0]; }

std::vector<std::vector<uint8_t>> VqImageTokenizer::decode_batch(const std::vector<CodeGrid>& grids, int64_t batch) const {
  std::vector<std::vector<uint8_t>> out;
  std::lock_guard<std::mutex> g(mu_);
  NoGradGuard ng;
  Rng rng(0);
  for (size_t s = 0; s < grids.size(); s += batch) {
    size_t e = std::min(grids.size(), s + batch);
    std::vector<int64_t> ids;
    for (size_t i = s; i < e; ++i) {
      check_code_grid(grids[i], codebook_size(), "code grid " + std::to_string(i));
      if (grids[i].rows != grid_rows() || grids[i].cols != grid_cols())
        throw_error("code grid ", i, " is ", grids[i].rows, "x", grids[i].cols, ", the tokenizer decodes ", grid_rows(),
                    "x", grid_cols());
      ids.insert(ids.end(), grids[i].codes.begin(), grids[i].codes.end());
    }
    Tensor x = model_->decode(Tensor::from_i64(ids, {(int64_t)(e - s), grid_rows(), grid_cols()}), rng);
    for (size_t n = 0; n < e - s; ++n) out.push_back(tensor_to_image(x, (int64_t)n));
  }
  return out;
}

std::vector<uint8_t> VqImageTokenizer::decode(const CodeGrid& grid) const { return decode_batch({grid}, 1)[0]; }

}  // namespace rynn::tok
