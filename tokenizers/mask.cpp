#include "tokenizers/mask.h"

#include "core/check.h"

namespace rynn::tok {

namespace {
void check_segments(const std::vector<Segment>& segs, int32_t T) {
  int32_t at = 0;
  for (const auto& s : segs) {
    RYNN_CHECK(s.begin == at && s.end >= s.begin) << "segment " << s.name << " [" << s.begin << ", " << s.end
                                                  << ") does not follow position " << at;
    at = s.end;
  }
  RYNN_CHECK(at == T) << "segments cover [0, " << at << "), the sample has " << T << " positions";
}
}  // namespace

std::vector<uint8_t> causal_mask(int32_t T) {
  RYNN_CHECK(T >= 0) << "T " << T;
  std::vector<uint8_t> m(size_t(T) * T, 0);
  for (int32_t q = 0; q < T; ++q)
    for (int32_t k = 0; k <= q; ++k) m[size_t(q) * T + k] = 1;
  return m;
}

std::vector<uint8_t> action_mask(const std::vector<Segment>& segs, int32_t T) {
  check_segments(segs, T);
  std::vector<uint8_t> m = causal_mask(T);
  for (size_t b = 0; b < segs.size(); ++b) {
    if (segs[b].kind != SegmentKind::kAction) continue;
    for (size_t a = 0; a < b; ++a) {
      if (segs[a].kind != SegmentKind::kAction) continue;
      for (int32_t q = segs[b].begin; q < segs[b].end; ++q)
        for (int32_t k = segs[a].begin; k < segs[a].end; ++k) m[size_t(q) * T + k] = 0;
    }
  }
  return m;
}

std::vector<uint8_t> build_mask(const Sample& s, MaskKind kind) {
  if (kind == MaskKind::kCausal || s.kind == SampleKind::kWm) return causal_mask(s.size());
  return action_mask(s.segments, s.size());
}

std::vector<uint8_t> render_mask(const std::vector<uint8_t>& mask, int32_t T, const std::vector<Segment>& segs,
                                 int32_t scale) {
  RYNN_CHECK(mask.size() == size_t(T) * T) << "mask has " << mask.size() << " cells, expected " << T << "^2";
  RYNN_CHECK(scale >= 1) << "scale " << scale;
  std::vector<uint8_t> boundary(T, 0);
  for (const auto& s : segs)
    if (s.begin < T) boundary[s.begin] = 1;
  const int32_t W = T * scale;
  std::vector<uint8_t> img(size_t(W) * W);
  for (int32_t y = 0; y < W; ++y)
    for (int32_t x = 0; x < W; ++x) {
      int32_t q = y / scale, k = x / scale;
      uint8_t v = mask[size_t(q) * T + k] ? 255 : ((boundary[q] || boundary[k]) ? 96 : 0);
      img[size_t(y) * W + x] = v;
    }
  return img;
}

}  // namespace rynn::tok
