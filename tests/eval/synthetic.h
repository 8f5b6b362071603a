#pragma once
// Structured synthetic images and clips for validating the metrics: a colour gradient with discs and
// rectangles that move at constant velocity, plus the corruptions the proxies must notice
// (blur, noise, frame shuffling). Deterministic from rynn::Rng.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "eval/image.h"

namespace rynn::eval::testing {

struct Shape {
  bool disc = true;
  double cy = 0, cx = 0, r = 1, vy = 0, vx = 0;  // px, px per frame
  float col[3] = {0, 0, 0};
};

struct Scene {
  float bg0[3] = {0, 0, 0}, bg1[3] = {1, 1, 1};  // left / right colours of the gradient
  std::vector<Shape> shapes;
};

inline Scene random_scene(Rng& rng, int h, int w, int n_shapes = 4) {
  Scene s;
  for (int c = 0; c < 3; ++c) {
    s.bg0[c] = float(rng.uniform());
    s.bg1[c] = float(rng.uniform());
  }
  for (int i = 0; i < n_shapes; ++i) {
    Shape sh;
    sh.disc = rng.uniform() < 0.5;
    sh.cy = rng.uniform(0, h);
    sh.cx = rng.uniform(0, w);
    sh.r = rng.uniform(2.0, std::max(h, w) / 4.0);
    sh.vy = rng.uniform(-1.5, 1.5);
    sh.vx = rng.uniform(-1.5, 1.5);
    for (int c = 0; c < 3; ++c) sh.col[c] = float(rng.uniform());
    s.shapes.push_back(sh);
  }
  return s;
}

// The scene at frame t (shapes moved by t * velocity), (h, w, 3).
inline Image render(const Scene& s, int h, int w, double t = 0) {
  Image img(h, w, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = w > 1 ? float(x) / (w - 1) : 0.f;
      for (int c = 0; c < 3; ++c) img.at(y, x, c) = (1 - a) * s.bg0[c] + a * s.bg1[c];
      for (const Shape& sh : s.shapes) {
        const double dy = y - (sh.cy + t * sh.vy), dx = x - (sh.cx + t * sh.vx);
        const bool in = sh.disc ? dy * dy + dx * dx < sh.r * sh.r : std::abs(dy) < sh.r && std::abs(dx) < 0.7 * sh.r;
        if (in)
          for (int c = 0; c < 3; ++c) img.at(y, x, c) = sh.col[c];
      }
    }
  return img;
}

inline Clip render_clip(const Scene& s, int h, int w, int frames) {
  Clip c;
  for (int t = 0; t < frames; ++t) c.push_back(render(s, h, w, t));
  return c;
}

// Separable Gaussian blur, replicated borders, radius ceil(3 sigma).
inline Image blur(const Image& in, double sigma) {
  if (sigma <= 0) return in;
  const int r = int(std::ceil(3 * sigma));
  std::vector<double> k(2 * r + 1);
  double sum = 0;
  for (int i = -r; i <= r; ++i) sum += (k[i + r] = std::exp(-0.5 * i * i / (sigma * sigma)));
  for (double& v : k) v /= sum;
  Image tmp(in.h, in.w, in.c), out(in.h, in.w, in.c);
  for (int y = 0; y < in.h; ++y)
    for (int x = 0; x < in.w; ++x)
      for (int c = 0; c < in.c; ++c) {
        double s = 0;
        for (int i = -r; i <= r; ++i) s += k[i + r] * in.at(y, std::clamp(x + i, 0, in.w - 1), c);
        tmp.at(y, x, c) = float(s);
      }
  for (int y = 0; y < in.h; ++y)
    for (int x = 0; x < in.w; ++x)
      for (int c = 0; c < in.c; ++c) {
        double s = 0;
        for (int i = -r; i <= r; ++i) s += k[i + r] * tmp.at(std::clamp(y + i, 0, in.h - 1), x, c);
        out.at(y, x, c) = float(s);
      }
  return out;
}

// Additive Gaussian noise, clipped to [0, 1].
inline Image add_noise(const Image& in, double sigma, Rng& rng) {
  Image out = in;
  for (float& v : out.px) v = std::clamp(float(v + sigma * rng.normal()), 0.f, 1.f);
  return out;
}

// Moves k of the clip's frames: k distinct positions chosen at random, their frames rotated by one place
// among them (so every chosen frame leaves its slot). k = 0 leaves the clip unchanged.
inline Clip shuffle_frames(const Clip& in, int k, Rng& rng) {
  const int T = int(in.size());
  k = std::min(k, T);
  if (k < 2) return in;
  std::vector<int> pos(T);
  for (int i = 0; i < T; ++i) pos[i] = i;
  for (int i = T - 1; i > 0; --i) std::swap(pos[i], pos[rng.randint(i + 1)]);
  pos.resize(k);
  Clip out = in;
  for (int i = 0; i < k; ++i) out[pos[i]] = in[pos[(i + 1) % k]];
  return out;
}

}  // namespace rynn::eval::testing
