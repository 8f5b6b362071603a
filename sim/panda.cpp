#include "sim/panda.h"

#include <cmath>

namespace rynn::sim::panda {

using mjcf::num;
using mjcf::vec;

const std::array<double, kArmJoints> kHomeQpos = {0.0, 0.196, 0.0, -2.618, 0.0, 2.94, 0.785};

namespace {
// Franka Panda joint limits (rad).
const double kLo[kArmJoints] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
const double kHi[kArmJoints] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
const double kMass[kArmJoints] = {4.0, 1.0, 3.0, 3.0, 1.5, 1.5, 0.7};

std::string joint(int i) {
  return "<joint name=\"panda_j" + std::to_string(i + 1) + "\" axis=\"0 0 1\" range=\"" + num(kLo[i]) + " " +
         num(kHi[i]) + "\" damping=\"0.5\" armature=\"0.1\"/>";
}
std::string inertial(int i) {
  return "<inertial pos=\"0 0 0\" mass=\"" + num(kMass[i]) + "\" diaginertia=\"0.02 0.02 0.01\"/>";
}
std::string capsule(const mjcf::Vec3& a, const mjcf::Vec3& b, double r, const char* color) {
  return "<geom class=\"panda_vis\" type=\"capsule\" fromto=\"" + vec(a) + " " + vec(b) + "\" size=\"" + num(r) +
         "\" rgba=\"" + color + "\"/>";
}
}  // namespace

std::string body_xml(const mjcf::Vec3& base) {
  const char* white = "0.92 0.92 0.95 1";
  const char* dark = "0.25 0.25 0.28 1";
  const double h = 0.7071068;
  std::string s;
  s += "<body name=\"panda_link0\" pos=\"" + vec(base) + "\">\n";
  s += capsule({0, 0, 0}, {0, 0, 0.2}, 0.07, dark);
  s += "<body name=\"panda_link1\" pos=\"0 0 0.333\">" + inertial(0) + joint(0);
  s += capsule({0, 0, -0.13}, {0, 0, 0}, 0.06, white);
  s += "<body name=\"panda_link2\" quat=\"" + vec(h, -h, 0) + " 0\">" + inertial(1) + joint(1);
  s += capsule({0, 0, 0}, {0, -0.316, 0}, 0.06, white);
  s += "<body name=\"panda_link3\" pos=\"0 -0.316 0\" quat=\"" + vec(h, h, 0) + " 0\">" + inertial(2) + joint(2);
  s += capsule({0, 0, 0}, {0.0825, 0, 0}, 0.055, white);
  s += "<body name=\"panda_link4\" pos=\"0.0825 0 0\" quat=\"" + vec(h, h, 0) + " 0\">" + inertial(3) + joint(3);
  s += capsule({0, 0, 0}, {-0.0825, 0, 0}, 0.055, white);
  s += capsule({-0.0825, 0, 0}, {-0.0825, 0.384, 0}, 0.05, white);
  s += "<body name=\"panda_link5\" pos=\"-0.0825 0.384 0\" quat=\"" + vec(h, -h, 0) + " 0\">" + inertial(4) +
       joint(4);
  s += capsule({0, 0, -0.05}, {0, 0, 0.02}, 0.05, white);
  s += "<body name=\"panda_link6\" quat=\"" + vec(h, h, 0) + " 0\">" + inertial(5) + joint(5);
  s += capsule({0, 0, 0}, {0.088, 0, 0}, 0.045, white);
  s += "<body name=\"panda_link7\" pos=\"0.088 0 0\" quat=\"" + vec(h, h, 0) + " 0\">" + inertial(6) + joint(6);
  s += capsule({0, 0, 0}, {0, 0, 0.06}, 0.04, dark);
  // Hand: rotated -45 deg about z like the Panda flange, so the fingers open along the hand's y axis.
  s += "<body name=\"panda_hand\" pos=\"0 0 0.107\" quat=\"" + vec(std::cos(-M_PI / 8), 0, 0) + " " +
       num(std::sin(-M_PI / 8)) + "\">";
  s += "<inertial pos=\"0 0 0.03\" mass=\"0.7\" diaginertia=\"0.003 0.001 0.003\"/>";
  s += "<geom class=\"panda_col\" type=\"box\" pos=\"0 0 0.03\" size=\"0.02 0.09 0.025\" rgba=\"" +
       std::string(white) + "\"/>";
  s += "<site name=\"grip\" pos=\"0 0 0.1034\" size=\"0.005\" rgba=\"1 0 0 0\"/>";
  s += "<camera name=\"eye_in_hand\" pos=\"0.06 0 0.02\" xyaxes=\"0 -1 0 -1 0 0\" fovy=\"75\"/>";
  for (int side = 0; side < 2; ++side) {
    const double sgn = side == 0 ? 1.0 : -1.0;
    s += std::string("<body name=\"panda_finger_") + (side == 0 ? "l" : "r") + "\" pos=\"0 0 0.0584\">";
    s += "<inertial pos=\"0 0 0.03\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>";
    s += std::string("<joint name=\"panda_finger_") + (side == 0 ? "l" : "r") + "\" type=\"slide\" axis=\"0 " +
         num(sgn) + " 0\" range=\"0 " + num(kFingerOpen) + "\" damping=\"5\" armature=\"0.01\"/>";
    s += "<geom class=\"panda_col\" type=\"box\" pos=\"0 " + num(sgn * 0.008) +
         " 0.045\" size=\"0.011 0.008 0.022\" friction=\"1.5 0.05 0.001\" rgba=\"" + dark + "\"/>";
    s += "</body>";
  }
  s += "</body></body></body></body></body></body></body></body>\n</body>\n";
  return s;
}

std::string actuator_xml() {
  std::string s;
  const double limit[kArmJoints] = {87, 87, 87, 87, 12, 12, 12};
  for (int i = 0; i < kArmJoints; ++i)
    s += "<motor name=\"panda_m" + std::to_string(i + 1) + "\" joint=\"panda_j" + std::to_string(i + 1) +
         "\" ctrlrange=\"" + num(-limit[i]) + " " + num(limit[i]) + "\"/>\n";
  for (const char* side : {"l", "r"})
    s += std::string("<position name=\"panda_grip_") + side + "\" joint=\"panda_finger_" + side +
         "\" kp=\"400\" ctrlrange=\"0 " + num(kFingerOpen) + "\" forcerange=\"-25 25\"/>\n";
  return s;
}

std::string contact_xml() { return "<exclude body1=\"panda_finger_l\" body2=\"panda_finger_r\"/>\n"; }

}  // namespace rynn::sim::panda
