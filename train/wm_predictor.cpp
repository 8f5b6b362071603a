#include "train/wm_predictor.h"

#include <chrono>

#include "core/autograd.h"
#include "core/check.h"
#include "core/ops/reduce.h"
#include "core/ops/shape_ops.h"

namespace rynn::train {

std::vector<uint8_t> ModelFramePredictor::reconstruct(const std::vector<uint8_t>& f) const {
  const int S = (int)run_.cfg.data.image_size;
  return run_.tok.image->decode(run_.tok.image->encode({f.data(), S, S, 3}));
}

std::vector<std::vector<uint8_t>> ModelFramePredictor::predict(const std::vector<std::vector<uint8_t>>& frames,
                                                               const std::vector<float>& action) {
  auto t0 = std::chrono::steady_clock::now();
  NoGradGuard ng;
  const int S = (int)run_.cfg.data.image_size;
  const bool wrist = run_.cfg.sequence.wrist;
  RYNN_CHECK(frames.size() == (wrist ? 2u : 1u)) << "world model: expected " << (wrist ? 2 : 1) << " views";
  tok::WmInput in;
  in.prompt = run_.tok.wm_prompt;
  in.current.front = run_.tok.image->encode({frames[0].data(), S, S, 3});
  if (wrist) in.current.wrist = run_.tok.image->encode({frames[1].data(), S, S, 3});
  in.action = action;
  in.next = in.current;  // placeholder codes: only the block structure of the next frames is used
  tok::Sample s = run_.tok.builder->build_wm(in);
  // The generated part starts at the first supervised image token (the t+1 frames).
  int64_t start = -1, stop = s.size();
  for (int64_t p = 0; p < s.size(); ++p)
    if (s.loss_kind[p] == (uint8_t)tok::LossKind::kImage) {
      if (start < 0) start = p;
    }
  RYNN_CHECK(start > 0) << "world model: sample has no next-frame block";
  if (s.ids.back() == run_.tok.vocab->special(tok::Special::kEos)) stop = s.size() - 1;
  const auto& codes = run_.tok.vocab->range(tok::RangeKind::kImageCode);

  nn::KVCache cache;
  std::vector<int64_t> ids(s.ids.begin(), s.ids.end());
  auto step = [&](int64_t from, int64_t to) {  // feeds ids[from, to), returns logits of the last one (V)
    std::vector<int64_t> tk(ids.begin() + from, ids.begin() + to), pos, blk(to - from, -1);
    for (int64_t p = from; p < to; ++p) pos.push_back(p);
    int64_t n = to - from;
    nn::DecoderOutput o = run_.model->decoder.forward_cached(Tensor::from_i64(tk, {1, n}), Tensor::from_i64(pos, {1, n}),
                                                             Tensor::from_i64(blk, {1, n}), cache);
    return slice(o.logits, 1, n - 1, n).contiguous();  // (1, 1, V)
  };
  Tensor last = step(0, start);
  for (int64_t p = start; p < stop; ++p) {
    if (codes.contains(s.ids[p])) {
      const float* l = last.data();
      int64_t best = codes.begin;
      for (int64_t v = codes.begin + 1; v < codes.end; ++v)
        if (l[v] > l[best]) best = v;
      ids[p] = best;
    }
    if (p + 1 < stop) last = step(p, p + 1);
  }
  // Read the generated grids back out of the next-frame image segments.
  std::vector<std::vector<uint8_t>> out;
  const int32_t rows = run_.tok.image->grid_rows(), cols = run_.tok.image->grid_cols();
  tok::CodeGrid g{rows, cols, {}};
  for (int64_t p = start; p < stop; ++p)
    if (codes.contains((int32_t)ids[p])) {
      g.codes.push_back(run_.tok.vocab->code_of((int32_t)ids[p]));
      if ((int32_t)g.codes.size() == rows * cols) {
        out.push_back(run_.tok.image->decode(g));
        g.codes.clear();
      }
    }
  RYNN_CHECK(out.size() == frames.size()) << "world model: generated " << out.size() << " frames for " << frames.size();
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace rynn::train
