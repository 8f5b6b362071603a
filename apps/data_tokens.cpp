// needs: train tokenizers data
// `rynn data tokens CONFIG --episode E --t T [--kind vla|wm]`: the layout of one training sample, for checking
// by eye. Loads the config as `rynn train` does (data and image tokenizer made on first use), builds the VLA or
// WM sample of episode E at time t exactly as the sampler would, prints its segments, id ranges and
// supervision as one JSON object, and writes a PNG of its attention mask.
//
// PNG layout: a strip of `margin` px on the top and on the left colours each segment by kind (text blue,
// state orange, front green, wrist cyan, action red, bos/eos grey; alternate segments darker), then the
// (T*scale, T*scale) mask: row = query position, column = key position, white = may attend, black = blocked,
// dark grey = blocked cells on a segment's first row/column (tok::render_mask).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "core/safetensors.h"
#include "data/preprocess.h"
#include "data/sampler.h"
#include "tokenizers/mask.h"
#include "tokenizers/sequence.h"
#include "train/dataset.h"
#include "train/run_config.h"
#include "train/tokenizer_set.h"
#include "train/trainer.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using rynn::tok::LossKind;
using rynn::tok::Sample;
using rynn::tok::Segment;
using rynn::tok::SegmentKind;

constexpr int kMargin = 12;  // px of the segment-colour strips

// BGR colour of a segment kind (OpenCV order).
cv::Vec3b segment_colour(const Segment& s, bool alternate) {
  cv::Vec3b c;
  switch (s.kind) {
    case SegmentKind::kText: c = {230, 120, 40}; break;
    case SegmentKind::kState: c = {40, 150, 250}; break;
    case SegmentKind::kImage: c = s.name.rfind("wrist", 0) == 0 ? cv::Vec3b{220, 210, 40} : cv::Vec3b{60, 200, 60}; break;
    case SegmentKind::kAction: c = {50, 50, 230}; break;
    default: c = {150, 150, 150}; break;
  }
  if (alternate)
    for (int i = 0; i < 3; ++i) c[i] = (uint8_t)(c[i] * 0.6);
  return c;
}

// mask: (T, T), 1 = may attend. Returns the PNG's side in px.
int write_mask_png(const std::string& path, const std::vector<uint8_t>& mask, const Sample& s, int scale) {
  const int T = s.size(), W = T * scale, side = kMargin + W;
  std::vector<uint8_t> grey = rynn::tok::render_mask(mask, T, s.segments, scale);  // (W, W)
  cv::Mat img(side, side, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int y = 0; y < W; ++y)
    for (int x = 0; x < W; ++x) {
      uint8_t g = grey[(size_t)y * W + x];
      img.at<cv::Vec3b>(kMargin + y, kMargin + x) = {g, g, g};
    }
  for (size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& seg = s.segments[i];
    cv::Vec3b c = segment_colour(seg, i % 2 == 1);
    for (int p = seg.begin * scale; p < seg.end * scale; ++p)
      for (int m = 0; m < kMargin - 2; ++m) {
        img.at<cv::Vec3b>(m, kMargin + p) = c;  // top strip: key positions
        img.at<cv::Vec3b>(kMargin + p, m) = c;  // left strip: query positions
      }
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) rynn::throw_error(path, ": PNG encoding failed");
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  rynn::write_file_atomic(path, std::string(buf.begin(), buf.end()));
  return side;
}

// Position ranges [lo, hi] (inclusive) where loss_kind == k.
json ranges_of(const Sample& s, LossKind k, int64_t* count) {
  json r = json::array();
  *count = 0;
  for (int32_t i = 0; i < s.size();) {
    if (s.loss_kind[i] != (uint8_t)k || s.labels[i] == rynn::tok::kIgnoreLabel) {
      ++i;
      continue;
    }
    int32_t j = i;
    while (j + 1 < s.size() && s.loss_kind[j + 1] == (uint8_t)k && s.labels[j + 1] != rynn::tok::kIgnoreLabel) ++j;
    r.push_back({i, j});
    *count += j - i + 1;
    i = j + 1;
  }
  return r;
}

const char* loss_name(uint8_t k) {
  switch ((LossKind)k) {
    case LossKind::kAction: return "action_ce";
    case LossKind::kImage: return "image_ce";
    default: return "none";
  }
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args a("data tokens", argv, {"--episode", "--t", "--kind", "--out", "--scale"});
  if (a.positional().empty()) rynn::throw_error("rynn data tokens: missing CONFIG (see --help)");
  const std::string config = a.positional()[0];
  const std::string kind = a.get("--kind", "vla");
  if (kind != "vla" && kind != "wm") rynn::throw_error("rynn data tokens: --kind must be vla or wm, got '", kind, "'");
  if (!a.has("--episode")) rynn::throw_error("rynn data tokens: missing --episode E (see --help)");
  const bool all = a.get("--episode", "") == "all";
  if (all && a.has("--out"))
    rynn::throw_error("rynn data tokens: --out names the mask PNG of one episode; --episode all writes none (drop --out)");
  const long E0 = all ? 0 : a.get_int("--episode", -1), t = a.get_int("--t", -1);
  if (!a.has("--t")) rynn::throw_error("rynn data tokens: missing --t T (see --help)");
  std::vector<std::string> overrides(a.positional().begin() + 1, a.positional().end());
  auto cfg = rynn::train::load_run_config(config, overrides);

  rynn::train::ensure_dataset(cfg.data, config);
  auto eps = rynn::train::load_episodes(cfg.data);
  if (E0 < 0 || E0 >= (long)eps.size())
    rynn::throw_error(cfg.data.path, ": --episode ", E0, " out of range: the data has ", eps.size(), " episodes (0..",
                      eps.size() - 1, ")");

  // Tokenizers as the run has them (when it exists), else built from the training split as `rynn train` does.
  auto split = rynn::data::split_episodes((int64_t)eps.size(), (uint64_t)cfg.data.split_seed, cfg.data.val_fraction);
  std::vector<rynn::data::Episode> train_eps;
  for (auto i : split.train) train_eps.push_back(eps.at(i));
  if (train_eps.empty()) rynn::throw_error(config, ": data: no training episodes after the validation split");
  const fs::path run_tok = fs::path(cfg.out_dir) / cfg.name / "tokenizer";
  const bool from_run = fs::exists(run_tok / "tokenizer.json");
  if (from_run)  // the run's ids for image codes are those of the image tokenizer it was trained with
    rynn::train::check_image_tokenizer_record(run_tok.string(), rynn::train::vq_dir(cfg),
                                              (fs::path(cfg.out_dir) / cfg.name).string());
  auto image = rynn::train::image_tokenizer_for(cfg, &train_eps);
  rynn::train::TokenizerSet tok = from_run ? rynn::train::TokenizerSet::load(cfg, run_tok.string(), image)
                                           : rynn::train::TokenizerSet::build(cfg, train_eps, image);

  for (long E = E0; E < (all ? (long)eps.size() : E0 + 1); ++E) {
    const rynn::data::Episode& ep = eps[E];
    const long last_t = kind == "vla" ? ep.length - 1 : ep.length - 2;  // WM needs frame t+1
    if (t < 0 || t > last_t)
      rynn::throw_error(cfg.data.path, ": episode ", E, ": --t ", t, " out of range for a ", kind,
                        " sample: the episode has ", ep.length, " frames, t must be in 0..", last_t);
    // The same inputs the sampler builds (data/sampler.cpp), encoding only the frames this sample uses.
    const size_t frame_px = (size_t)ep.height * ep.width * 3;
    const bool wrist = cfg.sequence.wrist && !ep.wrist.empty();
    auto frame = [&](long f) {
      rynn::tok::Frame fr;
      fr.front = tok.image->encode({ep.front.data() + f * frame_px, ep.height, ep.width, 3});
      if (wrist) fr.wrist = tok.image->encode({ep.wrist.data() + f * frame_px, ep.height, ep.width, 3});
      return fr;
    };
    const size_t D = (size_t)ep.action_dim;
    Sample s;
    if (kind == "vla") {
      rynn::tok::VlaInput in;
      in.prompt = tok.prompt_ids(ep.instruction);
      if (ep.state_dim > 0)
        in.state.assign(ep.state.begin() + t * ep.state_dim, ep.state.begin() + (t + 1) * ep.state_dim);
      for (long f = std::max(0L, t - (long)cfg.sequence.history + 1); f <= t; ++f) in.frames.push_back(frame(f));
      for (long k = 0; k < cfg.sequence.chunk; ++k) {
        long tk = std::min<long>(t + k, ep.length - 1);  // the last action repeated past the end
        in.actions.insert(in.actions.end(), ep.actions.begin() + tk * D, ep.actions.begin() + (tk + 1) * D);
      }
      s = tok.builder->build_vla(in);
    } else {
      rynn::tok::WmInput in;
      in.prompt = tok.wm_prompt;
      in.current = frame(t);
      in.next = frame(t + 1);
      in.action.assign(ep.actions.begin() + t * D, ep.actions.begin() + (t + 1) * D);
      s = tok.builder->build_wm(in);
    }
    const auto mask_kind = cfg.sequence.action_mask ? rynn::tok::MaskKind::kAction : rynn::tok::MaskKind::kCausal;
    std::vector<uint8_t> mask = rynn::tok::build_mask(s, mask_kind);

    // JSON: the library's layout plus id ranges, start positions and loss per segment.
    json j = rynn::tok::sample_layout_json(s, *tok.vocab);
    for (size_t i = 0; i < s.segments.size(); ++i) {
      const Segment& seg = s.segments[i];
      auto lo = std::min_element(s.ids.begin() + seg.begin, s.ids.begin() + seg.end);
      auto hi = std::max_element(s.ids.begin() + seg.begin, s.ids.begin() + seg.end);
      json& js = j["segments"][i];
      js["start"] = seg.begin;
      js["id_range"] = {*lo, *hi};
      std::string loss = "none";
      for (int32_t p = seg.begin; p < seg.end; ++p)
        if (s.labels[p] != rynn::tok::kIgnoreLabel) loss = loss_name(s.loss_kind[p]);
      js["loss"] = loss;
      js["token_ids"] = std::vector<int32_t>(s.ids.begin() + seg.begin, s.ids.begin() + seg.end);
    }
    int64_t n_action = 0, n_image = 0;
    json sup{{"convention", "labels[i] is the target of the logits at position i-1 (labels[0] unused)"},
             {"action_ce", {{"positions", ranges_of(s, LossKind::kAction, &n_action)}}},
             {"image_ce", {{"positions", ranges_of(s, LossKind::kImage, &n_image)}}}};
    sup["action_ce"]["count"] = n_action;
    sup["image_ce"]["count"] = n_image;
    if (s.kind == rynn::tok::SampleKind::kVla)
      sup["l1"] = {{"reads_positions", {0, s.prefix_len - 1}},
                   {"target_shape", {s.chunk, s.action_dim}},
                   {"target", cfg.sequence.target_bin_centres ? "bin centres" : "normalised raw chunk"}};
    j["supervision"] = sup;
    j["loss_per_position"] = json::array();
    for (int32_t p = 0; p < s.size(); ++p)
      j["loss_per_position"].push_back(s.labels[p] == rynn::tok::kIgnoreLabel ? 0 : s.loss_kind[p]);

    int64_t allowed = 0;
    for (auto m : mask) allowed += m;
    const int T = s.size();
    const int scale = (int)a.get_int("--scale", std::clamp(768 / std::max(1, T), 1, 16));
    if (scale < 1 || scale > 64) rynn::throw_error("rynn data tokens: --scale must be in 1..64, got ", scale);
    // --episode all: one JSON line per episode and no mask PNG (all masks of one t have the same layout).
    const std::string out =
        all ? "" : a.get("--out", "tokens_" + kind + "_e" + std::to_string(E) + "_t" + std::to_string(t) + ".png");
    const int side = all ? 0 : write_mask_png(out, mask, s, scale);

    j["config"] = config;
    j["episode"] = E;
    j["t"] = t;
    j["episode_length"] = ep.length;
    j["split"] = std::binary_search(split.val.begin(), split.val.end(), (int64_t)E) ? "val" : "train";
    j["instruction"] = ep.instruction;
    j["tokenizer"] = from_run ? run_tok.string() : std::string("built from the training split (no run yet)");
    j["vocab"] = tok.vocab->to_json();
    const bool causal = s.kind == rynn::tok::SampleKind::kWm || mask_kind == rynn::tok::MaskKind::kCausal;
    j["mask"] = {{"kind", causal ? "causal" : "action"},
                 {"allowed", allowed},
                 {"png", out},
                 {"scale", scale},
                 {"margin", kMargin},
                 {"side", side}};
    std::printf("%s\n", j.dump().c_str());
  }
  return 0;
}

}  // namespace

RYNN_COMMAND("data tokens", "layout of one VLA/WM training sample: segments, ids, labels, attention-mask PNG",
             "usage: rynn data tokens CONFIG --episode E|all --t T [--kind vla|wm] [--out FILE.png] [--scale S]\n"
             "                        [key.sub=value ...]\n"
             "Loads CONFIG as `rynn train` does (demos and image tokenizer made on first use; the run's tokenizer/\n"
             "when <out_dir>/<name> exists, else BPE and bins built from the training split) and builds the sample\n"
             "the sampler would: episode E (0-based, of all episodes read), time t (VLA: 0..length-1, WM: 0..length-2).\n"
             "Prints {kind, length, prefix_len, supervised, segments: [{name, kind, begin, end, start, length,\n"
             "id_range: [lo, hi], ids, token_ids, supervised, loss}], supervision: {action_ce, image_ce: {positions, count}, l1},\n"
             "loss_per_position, vocab, mask: {kind, allowed, png, scale, margin, side}, episode, t, split, ...}.\n"
             "Writes the attention mask as a PNG (default tokens_<kind>_e<E>_t<T>.png): side = margin + length*scale,\n"
             "coloured segment strips on the top/left margin, white = may attend (row = query, column = key).\n"
             "--episode all: the sample at time t of every episode, one JSON object per line, no PNG (mask.png \"\"; --out\n"
             "is refused).",
             run);
