#pragma once
// Tiny helpers for writing MJCF (MuJoCo XML) in C++ strings: number formatting and camera frames.
#include <array>
#include <string>

namespace rynn::sim::mjcf {

using Vec3 = std::array<double, 3>;

std::string num(double v);                      // shortest round-trip-ish text ("%.6g")
std::string vec(const Vec3& v);                 // "x y z"
std::string vec(double a, double b, double c);  // "a b c"
std::string rgba(const std::array<float, 4>& c);
// xyaxes attribute of a camera at `pos` looking at `target` with world z up (image right, image up).
std::string look_at(const Vec3& pos, const Vec3& target);
// quat attribute "w x y z" of a rotation by `yaw` radians about world z.
std::string yaw_quat(double yaw);

}  // namespace rynn::sim::mjcf
