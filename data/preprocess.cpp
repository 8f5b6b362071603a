#include "data/preprocess.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/rng.h"
#include "data/image.h"

namespace rynn::data {

namespace {
template <class T>
std::vector<T> keep_rows(const std::vector<T>& v, const std::vector<int64_t>& rows, size_t width) {
  if (v.empty()) return v;
  std::vector<T> out;
  out.reserve(rows.size() * width);
  for (int64_t r : rows) out.insert(out.end(), v.begin() + r * width, v.begin() + (r + 1) * width);
  return out;
}
}  // namespace

Episode no_op_filter(const Episode& e, double threshold) {
  RYNN_CHECK(e.action_dim >= 7) << "no_op_filter needs 6-D motion + gripper actions, got " << e.action_dim;
  std::vector<int64_t> kept;
  float last_gripper = 0;
  for (int64_t t = 0; t < e.length; ++t) {
    const float* a = &e.actions[t * e.action_dim];
    double n2 = 0;
    for (int k = 0; k < 6; ++k) n2 += double(a[k]) * a[k];
    const bool small = std::sqrt(n2) < threshold;
    const bool noop = kept.empty() ? small : (small && a[e.action_dim - 1] == last_gripper);
    if (noop) continue;
    kept.push_back(t);
    last_gripper = a[e.action_dim - 1];
  }
  Episode o = e;
  o.length = int64_t(kept.size());
  const size_t img = size_t(e.height) * e.width * 3;
  o.front = keep_rows(e.front, kept, img);
  o.wrist = keep_rows(e.wrist, kept, img);
  o.state = keep_rows(e.state, kept, size_t(e.state_dim));
  o.actions = keep_rows(e.actions, kept, size_t(e.action_dim));
  o.joint_states = keep_rows(e.joint_states, kept, size_t(e.joint_dim));
  o.sim_states = keep_rows(e.sim_states, kept, size_t(e.sim_state_dim));
  return o;
}

Episode resize(const Episode& e, int h, int w) {
  Episode o = e;
  if (e.front.empty() || (h == e.height && w == e.width)) return o;
  o.front = resize_frames(e.front, e.length, e.height, e.width, h, w);
  o.wrist = resize_frames(e.wrist, e.length, e.height, e.width, h, w);
  o.height = h;
  o.width = w;
  return o;
}

Episode crop_resize(const Episode& e, const CropBox& box, int h, int w) {
  if (box.whole() || e.front.empty()) return resize(e, h, w);
  Episode o = e;
  o.front = crop_resize_frames(e.front, e.length, e.height, e.width, box, h, w);
  o.wrist = e.wrist.empty() ? e.wrist : crop_resize_frames(e.wrist, e.length, e.height, e.width, {}, h, w);
  o.height = h;
  o.width = w;
  return o;
}

std::vector<uint8_t> crop_resize_frame(const std::vector<uint8_t>& img, int H, int W, const CropBox& box, int h, int w) {
  return crop_resize_frames(img, 1, H, W, box, h, w);
}

nlohmann::json crop_to_json(const CropBox& b) { return nlohmann::json::array({b.top, b.left, b.height, b.width}); }

Split split_episodes(int64_t n, uint64_t seed, double val_fraction) {
  RYNN_CHECK(n >= 0 && val_fraction >= 0 && val_fraction < 1) << n << " " << val_fraction;
  std::vector<int64_t> order(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[i] = i;
  Rng rng(seed);
  for (int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng.randint(i + 1)]);  // Fisher-Yates
  int64_t nval = int64_t(std::llround(val_fraction * double(n)));
  if (n >= 2 && val_fraction > 0) nval = std::clamp<int64_t>(nval, 1, n - 1);
  Split s;
  s.seed = seed;
  s.val.assign(order.begin(), order.begin() + nval);
  s.train.assign(order.begin() + nval, order.end());
  std::sort(s.val.begin(), s.val.end());
  std::sort(s.train.begin(), s.train.end());
  return s;
}

nlohmann::json split_to_json(const Split& s) { return {{"seed", s.seed}, {"train", s.train}, {"val", s.val}}; }

Split split_from_json(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("train") || !j.contains("val") || !j["train"].is_array() || !j["val"].is_array())
    throw_error(where, ": split: expected {seed, train: [..], val: [..]}");
  Split s;
  s.seed = j.value("seed", uint64_t(0));
  for (const auto& v : j["train"]) {
    if (!v.is_number_integer()) throw_error(where, ": split.train: not an integer");
    s.train.push_back(v.get<int64_t>());
  }
  for (const auto& v : j["val"]) {
    if (!v.is_number_integer()) throw_error(where, ": split.val: not an integer");
    s.val.push_back(v.get<int64_t>());
  }
  return s;
}

DimStats compute_stats(const std::vector<float>& x, int dim) {
  RYNN_CHECK(dim > 0 && x.size() % size_t(dim) == 0) << x.size() << " values, dim " << dim;
  DimStats s;
  const size_t n = x.size() / size_t(dim);
  s.count = int64_t(n);
  s.mean.assign(dim, 0);
  s.std.assign(dim, 0);
  s.min.assign(dim, n ? INFINITY : 0);
  s.max.assign(dim, n ? -INFINITY : 0);
  s.q01.assign(dim, 0);
  s.q99.assign(dim, 0);
  if (!n) return s;
  std::vector<double> col(n);
  for (int d = 0; d < dim; ++d) {
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      col[i] = x[i * dim + d];
      sum += col[i];
    }
    const double mean = sum / double(n);
    double ss = 0;
    for (double v : col) ss += (v - mean) * (v - mean);
    std::sort(col.begin(), col.end());
    auto q = [&](double p) {
      const double pos = p * double(n - 1);
      const size_t lo = size_t(std::floor(pos));
      const size_t hi = std::min(lo + 1, n - 1);
      return col[lo] + (pos - double(lo)) * (col[hi] - col[lo]);
    };
    s.mean[d] = mean;
    s.std[d] = std::sqrt(ss / double(n));
    s.min[d] = col.front();
    s.max[d] = col.back();
    s.q01[d] = q(0.01);
    s.q99[d] = q(0.99);
  }
  return s;
}

DimStats action_stats(const std::vector<Episode>& eps) {
  RYNN_CHECK(!eps.empty());
  std::vector<float> all;
  for (const auto& e : eps) {
    RYNN_CHECK(e.action_dim == eps[0].action_dim);
    all.insert(all.end(), e.actions.begin(), e.actions.end());
  }
  return compute_stats(all, eps[0].action_dim);
}

DimStats state_stats(const std::vector<Episode>& eps) {
  RYNN_CHECK(!eps.empty());
  std::vector<float> all;
  for (const auto& e : eps) {
    RYNN_CHECK(e.state_dim == eps[0].state_dim);
    all.insert(all.end(), e.state.begin(), e.state.end());
  }
  return compute_stats(all, eps[0].state_dim);
}

nlohmann::json stats_to_json(const DimStats& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"min", s.min}, {"max", s.max}, {"q01", s.q01}, {"q99", s.q99}, {"count", s.count}};
}

}  // namespace rynn::data
