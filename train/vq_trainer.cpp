#include "train/vq_trainer.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops.h"
#include "core/optim.h"
#include "core/progress.h"
#include "core/safetensors.h"
#include "core/threading.h"
#include "data/preprocess.h"
#include "nn/vq/losses.h"
#include "nn/vq/vqgan.h"
#include "tokenizers/vq_image_tokenizer.h"

namespace rynn::train {

namespace fs = std::filesystem;

nn::vq::VqGanConfig vq_model_config(const RunConfig& cfg) {
  nn::vq::VqGanConfig c;
  c.resolution = cfg.data.image_size;
  c.channels = cfg.vq.channels;
  c.channel_mult = cfg.vq.channel_mult;
  c.res_blocks = cfg.vq.res_blocks;
  c.attention = cfg.vq.attention;
  c.z_channels = cfg.vq.code_dim;
  c.codebook = cfg.vq.codebook;
  c.code_dim = cfg.vq.code_dim;
  c.beta = (float)cfg.vq.beta;
  c.l2_codes = cfg.vq.l2_codes;
  c.ema = cfg.vq.ema;
  c.restart_dead_codes = cfg.vq.restart_dead_codes;
  c.dead_after = std::max<int64_t>(20, cfg.vq.val_every / 2);
  return c;
}

namespace {

struct Frames {
  int64_t h = 0, w = 0;
  std::vector<const uint8_t*> ptr;
};

Frames collect(const std::vector<data::Episode>& eps, const std::vector<size_t>& which, int64_t stride) {
  Frames f;
  for (size_t i : which) {
    const auto& e = eps[i];
    f.h = e.height;
    f.w = e.width;
    size_t fs = (size_t)e.height * e.width * 3;
    for (int64_t t = 0; t < e.length; t += stride) {
      f.ptr.push_back(e.front.data() + t * fs);
      if (!e.wrist.empty()) f.ptr.push_back(e.wrist.data() + t * fs);
    }
  }
  return f;
}

std::vector<tok::ImageView> views(const Frames& f, const std::vector<int64_t>& idx) {
  std::vector<tok::ImageView> v;
  for (auto i : idx) v.push_back({f.ptr[i], (int32_t)f.h, (int32_t)f.w, 3});
  return v;
}

double psnr_u8(const uint8_t* a, const uint8_t* b, size_t n) {
  double mse = 0;
  for (size_t i = 0; i < n; ++i) {
    double d = (a[i] - b[i]) / 255.0;
    mse += d * d;
  }
  mse /= n;
  return mse <= 0 ? 100.0 : 10.0 * std::log10(1.0 / mse);
}

struct Validation {
  double psnr = 0, detail_psnr = 0, usage = 0;
};

// Mean PSNR (all pixels and the detail decile) and code usage over the validation frames.
Validation validate(nn::vq::VqGan& model, const Frames& val, int64_t codebook) {
  NoGradGuard ng;
  bool was = model.training();
  model.eval();
  Rng rng(0);
  double psnr = 0, detail = 0;
  std::set<int64_t> used;
  for (size_t s = 0; s < val.ptr.size(); s += 32) {
    std::vector<int64_t> idx;
    for (size_t i = s; i < std::min(val.ptr.size(), s + 32); ++i) idx.push_back((int64_t)i);
    auto v = views(val, idx);
    Tensor x = tok::images_to_tensor(v);
    Tensor codes = model.encode(x, rng);
    Tensor rec = model.decode(codes, rng);
    for (int64_t c : codes.to_vector_i64()) used.insert(c);
    for (size_t n = 0; n < idx.size(); ++n) {
      auto img = tok::tensor_to_image(rec, (int64_t)n);
      psnr += psnr_u8(img.data(), v[n].pixels, img.size());
      detail += detail_psnr(v[n], img.data());
    }
  }
  model.train(was);
  const double nv = (double)std::max<size_t>(1, val.ptr.size());
  return {psnr / nv, detail / nv, (double)used.size() / codebook};
}

void write_recon_png(nn::vq::VqGan& model, const Frames& val, const fs::path& path) {
  NoGradGuard ng;
  model.eval();
  Rng rng(0);
  std::vector<int64_t> idx;
  for (int64_t i = 0; i < 8 && i < (int64_t)val.ptr.size(); ++i) idx.push_back(i * (int64_t)val.ptr.size() / 8);
  if (idx.empty()) return;
  auto v = views(val, idx);
  Tensor rec = model.decode(model.encode(tok::images_to_tensor(v), rng), rng);
  const int H = (int)val.h, W = (int)val.w, s = std::max(1, 128 / W);
  cv::Mat sheet(2 * H * s, (int)idx.size() * W * s, CV_8UC3);
  for (size_t n = 0; n < idx.size(); ++n) {
    cv::Mat orig(H, W, CV_8UC3, const_cast<uint8_t*>(v[n].pixels));
    auto ri = tok::tensor_to_image(rec, (int64_t)n);
    cv::Mat rm(H, W, CV_8UC3, ri.data());
    cv::Mat a, b;
    cv::resize(orig, a, {W * s, H * s}, 0, 0, cv::INTER_NEAREST);
    cv::resize(rm, b, {W * s, H * s}, 0, 0, cv::INTER_NEAREST);
    a.copyTo(sheet(cv::Rect((int)n * W * s, 0, W * s, H * s)));
    b.copyTo(sheet(cv::Rect((int)n * W * s, H * s, W * s, H * s)));
  }
  cv::cvtColor(sheet, sheet, cv::COLOR_RGB2BGR);
  std::vector<uchar> buf;
  cv::imencode(".png", sheet, buf);
  write_file_atomic(path.string(), std::string(buf.begin(), buf.end()));
}

}  // namespace

double detail_psnr(const tok::ImageView& orig, const uint8_t* rec) {
  RYNN_CHECK(orig.channels == 3 && orig.height > 0 && orig.width > 0)
      << "detail_psnr: image " << orig.height << "x" << orig.width << "x" << orig.channels << " is not RGB";
  const std::vector<float> v = nn::vq::detail_weights(tok::images_to_tensor({orig}), 1.0f).to_vector();
  // The n / 10 pixels of highest d; ties (flat regions) go to the lower index, so the count is exact.
  std::vector<size_t> idx(v.size());
  for (size_t p = 0; p < idx.size(); ++p) idx[p] = p;
  const size_t top = std::max<size_t>(1, v.size() / 10);
  std::nth_element(idx.begin(), idx.begin() + (long)(top - 1), idx.end(),
                   [&](size_t a, size_t b) { return v[a] > v[b] || (v[a] == v[b] && a < b); });
  double mse = 0;
  size_t cnt = 0;
  for (size_t i = 0; i < top; ++i)
    for (int c = 0; c < 3; ++c) {
      double e = (rec[idx[i] * 3 + c] - orig.pixels[idx[i] * 3 + c]) / 255.0;
      mse += e * e;
      ++cnt;
    }
  mse /= (double)std::max<size_t>(1, cnt);
  return mse <= 0 ? 100.0 : 10.0 * std::log10(1.0 / mse);
}

VqTrainResult train_vq(const RunConfig& cfg, const std::vector<data::Episode>& eps, const std::string& dir,
                       const VqTrainOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  set_num_threads((int)cfg.train.threads);
  const VqConfig& vc = cfg.vq;
  if (eps.empty()) throw_error("tokenizer: no episodes to train on");
  // Episodes split 90/10 for training/validation frames (every 4th validation frame, to keep validation quick).
  std::vector<size_t> tr, va;
  for (size_t i = 0; i < eps.size(); ++i) (eps.size() >= 2 && i % 10 == 9 ? va : tr).push_back(i);
  if (va.empty()) va.push_back(eps.size() - 1);
  Frames train = collect(eps, tr, 1), val = collect(eps, va, 4);
  if (train.h != cfg.data.image_size || train.w != cfg.data.image_size)
    throw_error("tokenizer: frames are ", train.h, "x", train.w, ", config data.image_size is ", cfg.data.image_size);

  Rng init_rng((uint64_t)vc.seed);
  auto model = std::make_shared<nn::vq::VqGan>(vq_model_config(cfg), init_rng);
  model->train();
  nn::vq::PerceptualLoss perceptual(1234);
  std::unique_ptr<nn::vq::PatchDiscriminator> disc;
  if (vc.gan_weight > 0) disc = std::make_unique<nn::vq::PatchDiscriminator>(3, 32, 3, init_rng);
  AdamWConfig ac;
  ac.lr = (float)vc.lr;
  ac.beta1 = 0.5f;
  ac.beta2 = 0.9f;
  AdamW optim({ParamGroup{model->parameters(), 0.0f}}, ac);
  std::unique_ptr<AdamW> doptim;
  if (disc) doptim = std::make_unique<AdamW>(std::vector<ParamGroup>{ParamGroup{disc->parameters(), 0.0f}}, ac);
  LrSchedule sched;
  sched.kind = LrSchedule::Kind::Cosine;
  sched.base_lr = (float)vc.lr;
  sched.warmup_steps = std::min<int64_t>(100, vc.steps / 10);
  sched.total_steps = vc.steps;
  sched.min_lr = (float)vc.lr * 0.05f;

  Rng data_rng((uint64_t)vc.seed + 1), noise_rng((uint64_t)vc.seed + 2);
  const fs::path state_dir = fs::path(dir) / "train_state";
  int64_t start = 0;
  if (opt.resume && fs::exists(state_dir / "state.json")) {
    std::ifstream in(state_dir / "state.json");
    nlohmann::json j = nlohmann::json::parse(in);
    start = j.at("step").get<int64_t>();
    model->load_state_dict(load_safetensors((state_dir / "vq.safetensors").string()), true, state_dir.string());
    auto o = load_safetensors((state_dir / "optimizer.safetensors").string());
    optim.load_state({o.begin(), o.end()});
    uint64_t s[4];
    for (int i = 0; i < 4; ++i) s[i] = std::stoull(j.at("data_rng").at(i).get<std::string>());
    data_rng.set_state(s);
    for (int i = 0; i < 4; ++i) s[i] = std::stoull(j.at("noise_rng").at(i).get<std::string>());
    noise_rng.set_state(s);
  }
  fs::create_directories(dir);
  std::ofstream log(fs::path(dir) / "vq_metrics.jsonl", start > 0 ? std::ios::app : std::ios::trunc);
  Progress bar("tokenizer", vc.steps, start);
  VqTrainResult res;
  res.dir = dir;
  const int64_t N = (int64_t)train.ptr.size();
  for (int64_t step = start; step < vc.steps; ++step) {
    auto ts = std::chrono::steady_clock::now();
    std::vector<int64_t> idx;
    for (int64_t i = 0; i < vc.batch; ++i) idx.push_back(data_rng.randint(N));
    Tensor x = tok::images_to_tensor(views(train, idx));
    optim.zero_grad();
    nn::vq::VqGanOutput out = model->forward(x, noise_rng);
    Tensor rec_l1 = vc.detail_weight > 0
                        ? nn::vq::weighted_l1(out.recon, x, nn::vq::detail_weights(x, (float)vc.detail_weight))
                        : l1_loss(out.recon, x);
    Tensor loss = add(rec_l1, out.q.loss);
    if (vc.perceptual_weight > 0) loss = add(loss, scale(perceptual(out.recon, x), (float)vc.perceptual_weight));
    if (disc && step > vc.steps / 2) loss = add(loss, scale(nn::vq::hinge_g_loss(disc->forward(out.recon)), (float)vc.gan_weight));
    loss.backward();
    clip_grad_norm(model->parameters(), 1.0f);
    optim.step(sched.at(step));
    if (disc && step > vc.steps / 2) {
      doptim->zero_grad();
      Tensor dl = nn::vq::hinge_d_loss(disc->forward(x), disc->forward(out.recon.detach()));
      dl.backward();
      doptim->step(sched.at(step));
    }
    const int64_t done = step + 1;
    nlohmann::json line{{"step", done}, {"loss", loss.item()}, {"l1", rec_l1.item()}, {"codes_used_batch", out.q.codes_used},
                        {"perplexity", out.q.perplexity},
                        {"step_ms", 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count()}};
    if (done % vc.val_every == 0 || done == vc.steps) {
      auto tv = std::chrono::steady_clock::now();
      Validation va = validate(*model, val, vc.codebook);
      line["val_ms"] = 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - tv).count();
      line["elapsed_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      line["val_psnr"] = va.psnr;
      line["val_detail_psnr"] = va.detail_psnr;
      line["codebook_usage"] = va.usage;
      res.val_psnr = va.psnr;
      res.val_detail_psnr = va.detail_psnr;
      res.codebook_usage = va.usage;
      // Resumable state.
      fs::path tmp = fs::path(dir) / "train_state.tmp";
      fs::remove_all(tmp);
      fs::create_directories(tmp);
      save_safetensors((tmp / "vq.safetensors").string(), model->state_dict());
      auto os = optim.state();
      save_safetensors((tmp / "optimizer.safetensors").string(), std::map<std::string, Tensor>(os.begin(), os.end()));
      uint64_t s1[4], s2[4];
      data_rng.get_state(s1);
      noise_rng.get_state(s2);
      nlohmann::json st{{"step", done}, {"data_rng", nlohmann::json::array()}, {"noise_rng", nlohmann::json::array()}};
      for (int i = 0; i < 4; ++i) {
        st["data_rng"].push_back(std::to_string(s1[i]));
        st["noise_rng"].push_back(std::to_string(s2[i]));
      }
      write_file_atomic((tmp / "state.json").string(), st.dump(2));
      fs::remove_all(state_dir);
      fs::rename(tmp, state_dir);
    }
    log << line.dump() << "\n";
    log.flush();
    if (!opt.quiet) {
      char b[128];
      std::snprintf(b, sizeof b, "l1 %.4f codes %lld%s", rec_l1.item(), (long long)out.q.codes_used,
                    res.val_psnr > 0 ? (" val psnr " + std::to_string(res.val_psnr).substr(0, 5)).c_str() : "");
      bar.update(done, b);
    }
    res.steps = done;
  }
  if (res.steps == 0) res.steps = start;
  if (res.val_psnr == 0) {
    Validation va = validate(*model, val, vc.codebook);
    res.val_psnr = va.psnr;
    res.val_detail_psnr = va.detail_psnr;
    res.codebook_usage = va.usage;
  }
  tok::VqImageTokenizer::save(dir, *model);
  write_recon_png(*model, val, fs::path(dir) / "recon.png");
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json summary{{"steps", res.steps},          {"val_psnr", res.val_psnr},
                         {"val_detail_psnr", res.val_detail_psnr}, {"codebook_usage", res.codebook_usage},
                         {"seconds_this_process", res.seconds},
                         {"cpu_seconds_this_process", (double)std::clock() / CLOCKS_PER_SEC},  // all threads; wall time is inflated on a loaded machine
                         {"threads", num_threads()}, {"train_frames", N}, {"val_frames", (int64_t)val.ptr.size()},
                         {"image_size", cfg.data.image_size}, {"grid", vq_model_config(cfg).grid()}, {"codebook", vc.codebook},
                         {"front_crop", data::crop_to_json(cfg.data.crop)}};
  write_file_atomic((fs::path(dir) / "vq_train.json").string(), summary.dump(2) + "\n");
  return res;
}

}  // namespace rynn::train
