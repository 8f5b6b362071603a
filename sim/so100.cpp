#include "sim/so100.h"

namespace rynn::sim::so100 {

using mjcf::num;
using mjcf::vec;

const std::array<const char*, kJoints> kMotorNames = {"shoulder_pan", "shoulder_lift", "elbow_flex",
                                                       "wrist_flex",   "wrist_roll",    "gripper"};
const std::array<double, kJoints> kHomeQpos = {0.0, 0.0, 0.0, 0.0, 0.0, kJawOpen};
const std::array<double, kJoints> kLo = {-2.0, -1.9, -0.2, -1.8, -2.8, 0.0};
const std::array<double, kJoints> kHi = {2.0, 1.9, 2.9, 1.8, 2.8, kJawOpen};

namespace {
std::string hinge(int i, const char* axis) {
  return std::string("<joint name=\"so_") + kMotorNames[i] + "\" axis=\"" + axis + "\" range=\"" + num(kLo[i]) +
         " " + num(kHi[i]) + "\" damping=\"2\" armature=\"0.02\"/>";
}
std::string link(const mjcf::Vec3& a, const mjcf::Vec3& b, double r, const char* color) {
  return "<geom class=\"panda_vis\" type=\"capsule\" fromto=\"" + vec(a) + " " + vec(b) + "\" size=\"" + num(r) +
         "\" rgba=\"" + color + "\"/>";
}
}  // namespace

// Kinematic chain (all lengths in m): base -> pan axis z at 0.06; lift axis y; upper arm 0.12 along z;
// elbow axis y; forearm 0.13 along x; wrist flex axis y; wrist roll axis along the tool (pointing down at
// home); jaws 0.09 past the wrist.
std::string body_xml(const mjcf::Vec3& base) {
  const char* orange = "0.95 0.55 0.15 1";
  const char* black = "0.15 0.15 0.15 1";
  std::string s;
  s += "<body name=\"so_base\" pos=\"" + vec(base) + "\">";
  s += link({0, 0, 0}, {0, 0, 0.05}, 0.04, black);
  s += "<body name=\"so_shoulder\" pos=\"0 0 " + num(kShoulderZ) + "\"><inertial pos=\"0 0 0\" mass=\"0.3\" diaginertia=\"5e-4 5e-4 5e-4\"/>";
  s += hinge(0, "0 0 1");
  s += "<body name=\"so_upper\" pos=\"0 0 " + num(kLiftZ) + "\"><inertial pos=\"0 0 0.06\" mass=\"0.25\" diaginertia=\"5e-4 5e-4 1e-4\"/>";
  s += hinge(1, "0 1 0") + link({0, 0, 0}, {0, 0, kUpper}, 0.022, orange);
  s += "<body name=\"so_forearm\" pos=\"0 0 " + num(kUpper) + "\"><inertial pos=\"0.06 0 0\" mass=\"0.2\" diaginertia=\"1e-4 4e-4 4e-4\"/>";
  s += hinge(2, "0 1 0") + link({0, 0, 0}, {kForearm, 0, 0}, 0.02, orange);
  s += "<body name=\"so_wrist\" pos=\"" + num(kForearm) + " 0 0\"><inertial pos=\"0 0 0\" mass=\"0.1\" diaginertia=\"5e-5 5e-5 5e-5\"/>";
  s += hinge(3, "0 1 0") + link({0, 0, 0}, {0, 0, -kWristDrop}, 0.018, black);
  s += "<body name=\"so_hand\" pos=\"0 0 " + num(-kWristDrop) + "\"><inertial pos=\"0 0 -0.02\" mass=\"0.1\" diaginertia=\"5e-5 5e-5 5e-5\"/>";
  s += hinge(4, "0 0 1");
  s += "<geom class=\"panda_col\" type=\"box\" pos=\"0 0 -0.01\" size=\"0.015 0.04 0.01\" rgba=\"" + std::string(orange) + "\"/>";
  s += "<site name=\"grip\" pos=\"0 0 " + num(-kToolDrop) + "\" size=\"0.004\" rgba=\"1 0 0 0\"/>";
  s += "<camera name=\"eye_in_hand\" pos=\"0.03 0 -0.01\" xyaxes=\"0 -1 0 1 0 0\" fovy=\"75\"/>";
  for (int side = 0; side < 2; ++side) {
    const double sg = side == 0 ? 1.0 : -1.0;
    const std::string nm = side == 0 ? "so_jaw_l" : "so_jaw_r";
    s += "<body name=\"" + nm + "\" pos=\"0 0 -0.02\"><inertial pos=\"0 0 -0.02\" mass=\"0.02\" diaginertia=\"1e-6 1e-6 1e-6\"/>";
    s += "<joint name=\"" + (side == 0 ? std::string("so_gripper") : nm) + "\" type=\"slide\" axis=\"0 " + num(sg) +
         " 0\" range=\"0 " + num(kJawOpen) + "\" damping=\"2\"/>";
    s += "<geom class=\"panda_col\" type=\"box\" pos=\"0 " + num(sg * 0.006) +
         " -0.03\" size=\"0.01 0.006 0.02\" friction=\"1.5 0.05 0.001\" rgba=\"" + black + "\"/>";
    s += "</body>";
  }
  s += "</body></body></body></body></body></body>\n";
  return s;
}

std::string actuator_xml() {
  std::string s;
  const double kp[kJoints] = {100, 150, 100, 50, 20, 200};
  for (int i = 0; i < kJoints; ++i)
    s += std::string("<position name=\"so_") + kMotorNames[i] + "_act\" joint=\"so_" + kMotorNames[i] +
         "\" kp=\"" + num(kp[i]) + "\" ctrlrange=\"" + num(kLo[i]) + " " + num(kHi[i]) + "\"/>\n";
  return s;
}

std::string contact_xml() { return "<exclude body1=\"so_jaw_l\" body2=\"so_jaw_r\"/>\n"; }

// The second jaw mirrors the first (one gripper motor).
std::string equality_xml() { return "<joint joint1=\"so_jaw_r\" joint2=\"so_gripper\" polycoef=\"0 1 0 0 0\"/>\n"; }

}  // namespace rynn::sim::so100
