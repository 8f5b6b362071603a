#include "sim/goals.h"

#include <cmath>

#include "sim/env.h"

namespace rynn::sim {

namespace {
// Rotates the plane offset (dx, dy) by yaw.
std::array<double, 2> rot(double yaw, double dx, double dy) {
  return {std::cos(yaw) * dx - std::sin(yaw) * dy, std::sin(yaw) * dx + std::cos(yaw) * dy};
}

bool on_top(const Env& env, const ObjectDef& obj, const ObjectDef& ref) {
  auto p = env.body_pos(obj.name);
  std::array<double, 3> top;
  double yaw = 0;
  if (ref.shape == Shape::kCabinet) {
    top = env.site_pos(ref.name + "_topsite");
  } else {
    top = env.body_pos(ref.name);
    top[2] += top_offset(ref);
    yaw = env.body_yaw(ref.name);
  }
  const double dz = p[2] - top[2];
  // Centre above the top surface by about the object's half height (it rests, not held high above).
  if (dz < 0.3 * half_height(obj) || dz > half_height(obj) + 0.02) return false;
  if (ref.shape == Shape::kBox || ref.shape == Shape::kCabinet) {
    auto local = rot(-yaw, p[0] - top[0], p[1] - top[1]);
    return std::abs(local[0]) < ref.size[0] && std::abs(local[1]) < ref.size[1];
  }
  return std::hypot(p[0] - top[0], p[1] - top[1]) < footprint_radius(ref);
}

bool inside(const Env& env, const ObjectDef& obj, const ObjectDef& basket) {
  auto p = env.body_pos(obj.name);
  auto b = env.body_pos(basket.name);
  auto local = rot(-env.body_yaw(basket.name), p[0] - b[0], p[1] - b[1]);
  return std::abs(local[0]) < basket.size[0] && std::abs(local[1]) < basket.size[1] && p[2] > b[2] &&
         p[2] < b[2] + basket.size[2] + half_height(obj);
}
}  // namespace

bool goal_met(const Env& env, const Goal& g) {
  const TaskDef& t = env.def();
  switch (g.kind) {
    case Goal::kOn: return on_top(env, find_object(t, g.obj), find_object(t, g.ref));
    case Goal::kInside: return inside(env, find_object(t, g.obj), find_object(t, g.ref));
    case Goal::kDrawerOpen: return env.joint_qpos(g.ref + "_slide") >= g.value;
    case Goal::kButtonPressed: return env.button_pressed(g.ref);
    case Goal::kPushedForward: return env.body_pos(g.obj)[0] - env.start_pos(g.obj)[0] > g.value;
  }
  return false;
}

std::string describe(const Goal& g) {
  switch (g.kind) {
    case Goal::kOn: return "on(" + g.obj + ", " + g.ref + ")";
    case Goal::kInside: return "inside(" + g.obj + ", " + g.ref + ")";
    case Goal::kDrawerOpen: return "open(" + g.ref + ")";
    case Goal::kButtonPressed: return "pressed(" + g.ref + ")";
    case Goal::kPushedForward: return "pushed(" + g.obj + ")";
  }
  return "?";
}

}  // namespace rynn::sim
