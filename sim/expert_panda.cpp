#include <algorithm>
#include <cmath>
#include <functional>

#include "core/check.h"
#include "core/rng.h"
#include "sim/env.h"
#include "sim/expert.h"
#include "sim/goals.h"

namespace rynn::sim {

namespace {

using Vec3 = std::array<double, 3>;
constexpr double kSafeZ = kTableZ + 0.22;  // carry height of the grip site

struct Waypoint {
  Vec3 pos;
  double yaw = 0;       // gripper yaw about world z (fingers open along the rotated y axis)
  double grip = -1;     // -1 open, 0 half open, +1 closed
  double tol = 0.008;   // m: reached when closer
  int hold = 0;         // extra steps to wait once reached (gripper motion)
  int max_steps = 60;   // give up and go on
  double speed = 1.0;   // max |action| of the position part
  bool check_lift = false;  // on leaving: the grasped object must have come up, else re-plan
};

// Wraps a yaw into (-pi/2, pi/2]: the parallel gripper is symmetric under a half turn.
double wrap_half(double y) {
  while (y > M_PI / 2) y -= M_PI;
  while (y <= -M_PI / 2) y += M_PI;
  return y;
}

class PandaExpert : public Policy {
 public:
  PandaExpert(const Env& env, uint64_t seed, ExpertConfig cfg) : env_(env), rng_(seed), cfg_(cfg) {}

  void reset() override {
    goal_ = 0;
    wps_.clear();
    retries_ = 0;
  }

  std::vector<float> act(const Observation&) override {
    const TaskDef& t = env_.def();
    if (env_.t() == 0 && started_ != env_.init_index() + 1) {
      reset();
      started_ = env_.init_index() + 1;
    }
    // Plan the next skill when the current one is finished.
    while (wps_.empty()) {
      while (goal_ < t.goals.size() && goal_met(env_, t.goals[goal_])) ++goal_;
      if (goal_ >= t.goals.size()) {
        // Everything holds (or nothing left): find any goal that was undone, else idle.
        size_t undone = 0;
        while (undone < t.goals.size() && goal_met(env_, t.goals[undone])) ++undone;
        if (undone == t.goals.size() || retries_ >= cfg_.max_retries) return idle();
        goal_ = undone;
        ++retries_;
      }
      plan(t.goals[goal_]);
      step_in_wp_ = 0;
      if (wps_.empty()) return idle();
    }
    const Waypoint& w = wps_.front();
    std::vector<float> a = track(w);
    ++step_in_wp_;
    const Vec3 p = env_.eef_pos();
    const double dist = std::hypot(p[0] - w.pos[0], p[1] - w.pos[1], p[2] - w.pos[2]);
    if (dist < w.tol && reached_at_ < 0) reached_at_ = step_in_wp_;
    if ((reached_at_ >= 0 && step_in_wp_ - reached_at_ >= w.hold) || step_in_wp_ >= w.max_steps) {
      const bool lifted = !w.check_lift || env_.body_pos(lift_obj_)[2] > lift_z0_ + 0.03;
      if (lifted) {
        wps_.erase(wps_.begin());
      } else {  // the grasp failed: re-plan this goal from the object's new pose
        wps_.clear();
        if (++retries_ > cfg_.max_retries) goal_ = env_.def().goals.size();
      }
      step_in_wp_ = 0;
      reached_at_ = -1;
    }
    return a;
  }

 private:
  std::vector<float> idle() { return {0, 0, 0, 0, 0, 0, -1}; }

  std::vector<float> track(const Waypoint& w) {
    const Vec3 p = env_.eef_pos();
    std::vector<float> a(7, 0.0f);
    for (int k = 0; k < 3; ++k) {
      double v = (w.pos[k] - p[k]) / 0.05 + cfg_.action_noise * rng_.normal();
      a[k] = static_cast<float>(std::clamp(v, -w.speed, w.speed));
    }
    // Orientation: pointing down, yawed. Target rotation columns x, y, z in the world frame.
    const double c = std::cos(w.yaw), s = std::sin(w.yaw);
    const double R[9] = {c, s, 0, s, -c, 0, 0, 0, -1};  // row-major; columns x = (c,s,0), y = (s,-c,0), z = down
    auto cur = env_.eef_mat();
    double qt[4], qc[4], err[3], world[3];
    mju_mat2Quat(qt, R);
    mju_mat2Quat(qc, cur.data());
    mju_subQuat(err, qt, qc);
    mju_rotVecQuat(world, err, qc);
    for (int k = 0; k < 3; ++k) {
      double v = world[k] / 0.5 + cfg_.action_noise * rng_.normal();
      a[3 + k] = static_cast<float>(std::clamp(v, -1.0, 1.0));
    }
    a[6] = static_cast<float>(w.grip);
    return a;
  }

  double jit() { return rng_.uniform(-cfg_.point_noise, cfg_.point_noise); }

  // Yaw for grasping object o: fingers across its narrow side (boxes), any for round things.
  double grasp_yaw(const ObjectDef& o) {
    if (o.shape != Shape::kBox) return 0.0;
    double y = env_.body_yaw(o.name);
    if (o.size[1] > o.size[0]) y += M_PI / 2;
    return wrap_half(y);
  }

  void plan(const Goal& g) {
    const TaskDef& t = env_.def();
    wps_.clear();
    switch (g.kind) {
      case Goal::kOn:
      case Goal::kInside: plan_pick_place(find_object(t, g.obj), find_object(t, g.ref), g); break;
      case Goal::kDrawerOpen: plan_drawer(find_object(t, g.ref), g.value); break;
      case Goal::kButtonPressed: plan_button(find_object(t, g.ref)); break;
      case Goal::kPushedForward: plan_push(find_object(t, g.obj), env_.start_pos(g.obj)[0] + g.value); break;
    }
    // Rise first when low (the home pose is only 9 cm above the table): moving sideways at that height
    // would sweep the fingers through tall objects.
    const Vec3 p = env_.eef_pos();
    if (!wps_.empty() && p[2] < wps_.front().pos[2] - 0.03) {
      Waypoint up = wps_.front();
      up.pos = {p[0], p[1], wps_.front().pos[2]};
      up.tol = 0.02;
      up.hold = 0;
      up.check_lift = false;
      wps_.insert(wps_.begin(), up);
    }
  }

  void plan_pick_place(const ObjectDef& o, const ObjectDef& ref, const Goal& g) {
    const Vec3 op = env_.body_pos(o.name);
    const double hh = half_height(o);
    const double bottom = op[2] - hh;
    const double gz = std::min(std::max(op[2], bottom + 0.025), op[2] + hh - 0.012);
    const double yaw = grasp_yaw(o);
    const double gx = op[0] + jit(), gy = op[1] + jit();
    // Place point: centre of ref's top (+ offset, rotated with ref), object's centre hh above it.
    Vec3 top;
    double ryaw = 0;
    if (ref.shape == Shape::kCabinet) {
      top = env_.site_pos(ref.name + "_topsite");
    } else {
      top = env_.body_pos(ref.name);
      top[2] += top_offset(ref);
      ryaw = env_.body_yaw(ref.name);
    }
    const double ox = std::cos(ryaw) * g.offset[0] - std::sin(ryaw) * g.offset[1];
    const double oy = std::sin(ryaw) * g.offset[0] + std::cos(ryaw) * g.offset[1];
    const double release = ref.shape == Shape::kBasket ? 0.02 : 0.008;
    const double pz = top[2] + hh + release + (gz - op[2]);
    const double px = top[0] + ox + jit(), py = top[1] + oy + jit();
    const double carry = std::max(kSafeZ, top[2] + 0.1 + hh + (gz - op[2]));
    wps_.push_back({{gx, gy, std::max(kSafeZ - 0.06, op[2] + hh + 0.08)}, yaw, -1, 0.012, 2, 60});
    wps_.push_back({{gx, gy, gz}, yaw, -1, 0.006, 2, 40, 0.6});
    wps_.push_back({{gx, gy, gz}, yaw, 1, 0.05, 8, 12});
    lift_obj_ = o.name;
    lift_z0_ = op[2];
    wps_.push_back({{gx, gy, carry}, yaw, 1, 0.015, 0, 50});
    wps_.back().check_lift = true;
    wps_.push_back({{px, py, carry}, yaw, 1, 0.012, 2, 70});
    wps_.push_back({{px, py, pz}, yaw, 1, 0.006, 2, 40, 0.5});
    wps_.push_back({{px, py, pz}, yaw, -1, 0.05, 6, 10});
    wps_.push_back({{px, py, carry}, yaw, -1, 0.02, 0, 30});
  }

  void plan_drawer(const ObjectDef& cab, double open) {
    const Vec3 h = env_.site_pos(cab.name + "_handlesite");
    const double x = h[0] + jit() * 0.5, y = h[1] + jit() * 0.5;
    wps_.push_back({{x, y, h[2] + 0.1}, 0, 0, 0.01, 2, 60});
    wps_.push_back({{x, y, h[2]}, 0, 0, 0.006, 2, 40, 0.6});
    wps_.push_back({{x, y, h[2]}, 0, 1, 0.05, 8, 12});
    wps_.push_back({{x, y - open - 0.035, h[2]}, 0, 1, 0.01, 2, 60, 0.5});
    wps_.push_back({{x, y - open - 0.035, h[2]}, 0, -1, 0.05, 5, 8});
    wps_.push_back({{x, y - open - 0.035, h[2] + 0.12}, 0, -1, 0.02, 0, 30});
  }

  void plan_button(const ObjectDef& b) {
    const Vec3 p = env_.body_pos(b.name);
    const double top = p[2] + top_offset(b);  // body origin is the base's centre
    const double x = p[0] + jit(), y = p[1] + jit();
    // The pads reach 2.2 cm below the grip site: press the cap down by about 1.4 cm.
    wps_.push_back({{x, y, top + 0.022 + 0.06}, 0, 1, 0.008, 2, 60});
    wps_.push_back({{x, y, top + 0.022 - 0.016}, 0, 1, 0.004, 4, 30, 0.4});
    wps_.push_back({{x, y, top + 0.022 + 0.08}, 0, 1, 0.02, 0, 30});
  }

  void plan_push(const ObjectDef& o, double x_goal) {
    const Vec3 p = env_.body_pos(o.name);
    const double r = footprint_radius(o);
    // Closed fingers (yaw 0: 2.2 cm deep in x), pads 5 mm above the table, start 4.5 cm behind the object.
    const double z = kTableZ + 0.027, y = p[1] + jit();
    const double x0 = p[0] - r - 0.045;
    const double x1 = x_goal + 0.03 - r - 0.011;
    wps_.push_back({{x0, y, kTableZ + 0.1}, 0, 1, 0.01, 2, 60});
    wps_.push_back({{x0, y, z}, 0, 1, 0.006, 2, 40, 0.6});
    wps_.push_back({{x1, y, z}, 0, 1, 0.01, 2, 80, 0.4});
    wps_.push_back({{x1 - 0.03, y, kTableZ + 0.12}, 0, 1, 0.02, 0, 30});
  }

  const Env& env_;
  Rng rng_;
  ExpertConfig cfg_;
  size_t goal_ = 0;
  std::vector<Waypoint> wps_;
  int step_in_wp_ = 0, reached_at_ = -1, retries_ = 0, started_ = 0;
  std::string lift_obj_;  // the object the current pick must lift
  double lift_z0_ = 0;
};

}  // namespace

std::unique_ptr<Policy> make_panda_expert(const Env& env, uint64_t seed, ExpertConfig cfg) {
  return std::make_unique<PandaExpert>(env, seed, cfg);
}

std::unique_ptr<Policy> make_expert(const Env& env, uint64_t seed) {
  if (env.def().robot == Robot::kPanda) return make_panda_expert(env, seed);
  return make_so100_expert(env, seed);
}

}  // namespace rynn::sim
