#pragma once
// An SO100-style arm: 5 revolute joints (shoulder_pan, shoulder_lift, elbow_flex, wrist_flex, wrist_roll)
// and a gripper (two coupled slide jaws), all driven by position actuators that take absolute joint targets.
// Names: joints so_<motor>; actuators so_<motor>_act; site "grip" between the jaws; camera "eye_in_hand".
#include <array>
#include <string>

#include "sim/mjcf.h"

namespace rynn::sim::so100 {

constexpr int kJoints = 6;  // 5 arm joints + gripper
extern const std::array<const char*, kJoints> kMotorNames;
extern const std::array<double, kJoints> kHomeQpos;  // gripper entry: jaw opening (m, each jaw)
extern const std::array<double, kJoints> kLo, kHi;   // joint limits
constexpr double kJawOpen = 0.03;
// Geometry of the chain (m), shared by the MJCF and the analytic forward kinematics (so100_ik.h).
constexpr double kShoulderZ = 0.06, kLiftZ = 0.03, kUpper = 0.14, kForearm = 0.15, kWristDrop = 0.04,
                 kToolDrop = 0.05;

std::string body_xml(const mjcf::Vec3& base);
std::string actuator_xml();
std::string contact_xml();
std::string equality_xml();

}  // namespace rynn::sim::so100
