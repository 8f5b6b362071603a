#include "sim/mjcf.h"

#include <cmath>
#include <cstdio>

namespace rynn::sim::mjcf {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", std::abs(v) < 1e-12 ? 0.0 : v);
  return b;
}
std::string vec(double a, double b, double c) { return num(a) + " " + num(b) + " " + num(c); }
std::string vec(const Vec3& v) { return vec(v[0], v[1], v[2]); }
std::string rgba(const std::array<float, 4>& c) { return vec(c[0], c[1], c[2]) + " " + num(c[3]); }

std::string look_at(const Vec3& pos, const Vec3& target) {
  Vec3 f = {target[0] - pos[0], target[1] - pos[1], target[2] - pos[2]};
  double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (auto& x : f) x /= n;
  // right = f x z_world, up = right x f
  Vec3 r = {f[1], -f[0], 0.0};
  double rn = std::sqrt(r[0] * r[0] + r[1] * r[1]);
  r[0] /= rn;
  r[1] /= rn;
  Vec3 u = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  return vec(r) + " " + vec(u);
}

std::string yaw_quat(double yaw) { return num(std::cos(yaw / 2)) + " 0 0 " + num(std::sin(yaw / 2)); }

}  // namespace rynn::sim::mjcf
