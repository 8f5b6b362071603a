#pragma once
// A 7-joint arm with Panda-like kinematics (link offsets 0.333/0.316/0.0825/0.384/0.088/0.107 m, joint limits
// of the Franka Panda), primitive geoms and a parallel two-finger gripper, as MJCF fragments.
// Names: joints panda_j1..panda_j7, panda_finger_l/_r; motors panda_m1..panda_m7; gripper actuators
// panda_grip_l/_r; site "grip" (between the finger pads; z axis points out of the hand); camera "eye_in_hand".
#include <array>
#include <string>

#include "sim/mjcf.h"

namespace rynn::sim::panda {

constexpr int kArmJoints = 7;
constexpr double kFingerOpen = 0.04;  // each finger's travel (m): 8 cm opening

// Joint positions of the home pose: gripper pointing straight down in front of the base.
extern const std::array<double, kArmJoints> kHomeQpos;

std::string body_xml(const mjcf::Vec3& base);  // <body name="panda_link0" ...> ... </body>
std::string actuator_xml();                    // entries for <actuator>
std::string contact_xml();                     // entries for <contact>

}  // namespace rynn::sim::panda
