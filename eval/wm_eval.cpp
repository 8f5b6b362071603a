#include "eval/wm_eval.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>

#include "core/check.h"
#include "core/progress.h"
#include "eval/fvd_proxy.h"
#include "eval/image.h"
#include "eval/lpips_proxy.h"
#include "eval/overlay.h"
#include "eval/psnr.h"
#include "eval/ssim.h"

namespace rynn::eval {

namespace {

Image to_image(const RgbFrame& f) {
  Image im(f.h, f.w, 3);
  for (size_t i = 0; i < im.px.size(); ++i) im.px[i] = f.rgb[i] / 255.0f;
  return im;
}

void check_views(const std::vector<RgbFrame>& got, const std::vector<RgbFrame>& want, const std::string& what) {
  if (got.size() != want.size())
    throw_error(what, ": ", got.size(), " views, expected ", want.size());
  for (size_t v = 0; v < got.size(); ++v) {
    if (got[v].h != want[v].h || got[v].w != want[v].w || got[v].rgb.size() != size_t(got[v].h) * got[v].w * 3)
      throw_error(what, ": view ", v, " is ", got[v].h, "x", got[v].w, "x3 (", got[v].rgb.size(), " bytes), expected ",
                  want[v].h, "x", want[v].w, "x3");
  }
}

// Running sums of one comparison (a = compared frames, b = their targets).
struct Accumulator {
  double psnr = 0, ssim = 0, lpips = 0;
  int64_t frames = 0;
  std::vector<double> psnr_step, ssim_step;
  std::vector<int64_t> n_step;
  std::vector<Clip> real, fake;  // one clip per episode and view

  explicit Accumulator(int horizon) : psnr_step(horizon, 0), ssim_step(horizon, 0), n_step(horizon, 0) {}
  void add(const Image& a, const Image& b, int step) {
    const double p = eval::psnr(a, b), s = eval::ssim(a, b);
    psnr += p;
    ssim += s;
    lpips += lpips_proxy(a, b);
    ++frames;
    psnr_step[step] += p;
    ssim_step[step] += s;
    ++n_step[step];
  }
  WmMetrics result() const {
    WmMetrics m;
    m.frames = frames;
    if (frames) {
      m.psnr = psnr / frames;
      m.ssim = ssim / frames;
      m.lpips_proxy = lpips / frames;
    }
    for (size_t t = 0; t < n_step.size(); ++t)
      if (n_step[t]) {
        m.psnr_per_step.push_back(psnr_step[t] / n_step[t]);
        m.ssim_per_step.push_back(ssim_step[t] / n_step[t]);
      }
    bool clips_ok = real.size() >= 2;
    for (const auto& c : real) clips_ok = clips_ok && c.size() >= 2;
    if (clips_ok) m.fvd_proxy = fvd_proxy(real, fake);
    return m;
  }
};

cv::Mat frame_mat(const RgbFrame& f) { return rgb_to_mat(f.rgb.data(), f.h, f.w); }

}  // namespace

WmResult evaluate_world_model(const std::vector<WmEpisode>& episodes, FramePredictor& model,
                              FrameReference* reference, const WmEvalOptions& opt) {
  RYNN_CHECK(opt.horizon >= 1) << "horizon = " << opt.horizon;
  size_t n = episodes.size();
  if (opt.max_episodes > 0) n = std::min(n, static_cast<size_t>(opt.max_episodes));
  if (n == 0) throw_error("wm eval: no held-out episodes");
  if (opt.videos > 0) {
    if (opt.video_dir.empty()) throw_error("wm eval: videos > 0 needs a video directory");
    std::filesystem::create_directories(opt.video_dir);
  }
  WmResult r;
  r.horizon = opt.horizon;
  Accumulator truth_acc(opt.horizon), ref_acc(opt.horizon), ceil_acc(opt.horizon);
  // Predicted steps of an episode: the horizon, or T - 1 for a shorter one.
  auto steps_of = [&](const WmEpisode& ep) { return std::min<int>(opt.horizon, static_cast<int>(ep.frames.size()) - 1); };
  std::unique_ptr<Progress> bar;
  int64_t total = 0, predicted = 0;
  for (size_t e = 0; e < n; ++e) total += std::max(0, steps_of(episodes[e]));
  if (opt.progress) bar = std::make_unique<Progress>("world model", total);
  for (size_t e = 0; e < n; ++e) {
    const WmEpisode& ep = episodes[e];
    const std::string what = "wm eval: episode " + (ep.name.empty() ? std::to_string(e) : ep.name);
    if (ep.frames.size() < 2) throw_error(what, ": needs at least 2 frames, has ", ep.frames.size());
    const int steps = steps_of(ep);
    if (static_cast<int>(ep.actions.size()) < steps)
      throw_error(what, ": ", ep.actions.size(), " actions for ", steps, " steps");
    const auto& first = ep.frames[0];
    if (first.empty()) throw_error(what, ": no views");
    if (r.views == 0) r.views = static_cast<int>(first.size());
    if (static_cast<int>(first.size()) != r.views) throw_error(what, ": ", first.size(), " views, others have ", r.views);
    for (size_t t = 0; t <= static_cast<size_t>(steps); ++t) check_views(ep.frames[t], first, what + " frame " + std::to_string(t));

    model.reset();
    std::vector<RgbFrame> cur = first;
    const size_t base = truth_acc.real.size();
    for (int v = 0; v < r.views; ++v) {
      truth_acc.real.emplace_back();
      truth_acc.fake.emplace_back();
      ref_acc.real.emplace_back();
      ref_acc.fake.emplace_back();
      ceil_acc.real.emplace_back();
      ceil_acc.fake.emplace_back();
    }
    std::vector<cv::Mat> video;
    const bool record = static_cast<int>(e) < opt.videos;
    for (int t = 0; t < steps; ++t) {
      const auto p0 = std::chrono::steady_clock::now();
      std::vector<RgbFrame> pred = model.predict(cur, ep.actions[t]);
      r.predict_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - p0).count();
      if (bar) bar->update(++predicted, "episode " + std::to_string(e + 1) + "/" + std::to_string(n));
      check_views(pred, first, what + " step " + std::to_string(t) + ": prediction");
      const auto& truth = ep.frames[t + 1];
      std::vector<RgbFrame> ref;
      if (reference) {
        ref = reference->reconstruct(truth);
        check_views(ref, first, what + " step " + std::to_string(t) + ": reference");
      }
      std::vector<cv::Mat> rows;
      for (int v = 0; v < r.views; ++v) {
        const Image pi = to_image(pred[v]), ti = to_image(truth[v]);
        truth_acc.add(pi, ti, t);
        truth_acc.fake[base + v].push_back(pi);
        truth_acc.real[base + v].push_back(ti);
        if (reference) {
          const Image ri = to_image(ref[v]);
          ref_acc.add(pi, ri, t);
          ref_acc.fake[base + v].push_back(pi);
          ref_acc.real[base + v].push_back(ri);
          ceil_acc.add(ri, ti, t);
          ceil_acc.fake[base + v].push_back(ri);
          ceil_acc.real[base + v].push_back(ti);
        }
        if (record) {
          std::vector<cv::Mat> panels = {frame_mat(pred[v]), frame_mat(truth[v])};
          if (reference) panels.push_back(frame_mat(ref[v]));
          rows.push_back(hstack_panels(panels, std::max(pred[v].h, 160)));
        }
      }
      if (record) {
        const std::string head = reference ? "predicted | truth | reference" : "predicted | truth";
        video.push_back(add_caption(vstack(rows), {ep.name, head + "   step " + std::to_string(t + 1)}));
      }
      cur = std::move(pred);
    }
    if (record && !video.empty()) {
      std::string name = ep.name.empty() ? "episode" + std::to_string(e) : ep.name;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '_';
      const std::string path = opt.video_dir + "/wm_" + name + ".mp4";
      write_mp4_atomic(path, video, opt.video_fps);
      r.videos.push_back(path);
    }
    ++r.episodes;
  }
  if (bar) bar->finish();
  r.vs_truth = truth_acc.result();
  if (reference) {
    r.vs_reference = ref_acc.result();
    r.reference_vs_truth = ceil_acc.result();
  }
  return r;
}

}  // namespace rynn::eval
