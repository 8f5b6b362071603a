// The SO100-style arm's expert: plans Cartesian waypoints for every goal (pick above, descend, close, lift,
// carry, lower, open, rise), turns them into one target per control step, and solves the whole joint
// trajectory at once with Ceres (so100_ik.h). Actions are the absolute joint targets of that trajectory.
#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/rng.h"
#include "sim/env.h"
#include "sim/expert.h"
#include "sim/so100_ik.h"

namespace rynn::sim {

namespace {

using Vec3 = std::array<double, 3>;

struct Key {
  Vec3 pos;      // world
  double yaw;    // jaw yaw
  double grip;   // jaw opening target (m)
  int hold = 0;  // steps to stay
};

class So100Expert : public Policy {
 public:
  So100Expert(const Env& env, uint64_t seed) : env_(env), rng_(seed) {}

  void reset() override { plan_.clear(); }

  std::vector<float> act(const Observation& obs) override {
    if (plan_.empty() || env_.t() == 0) plan(obs);
    const size_t t = std::min<size_t>(env_.t(), plan_.size() - 1);
    return plan_[t];
  }

 private:
  double jit(double a) { return rng_.uniform(-a, a); }

  void plan(const Observation& obs) {
    const TaskDef& def = env_.def();
    std::vector<Key> keys;
    const Vec3 eef = env_.eef_pos();
    keys.push_back({eef, 0.0, so100::kJawOpen, 0});
    for (const auto& g : def.goals) {
      const ObjectDef& o = find_object(def, g.obj);
      const ObjectDef& ref = find_object(def, g.ref);
      const Vec3 p = env_.body_pos(o.name);
      const double hh = half_height(o);
      const double yaw = o.shape == Shape::kBox ? std::remainder(env_.body_yaw(o.name), M_PI / 2) : 0.0;
      const double gz = std::max(p[2], p[2] - hh + 0.012);
      const double gx = p[0] + jit(0.003), gy = p[1] + jit(0.003);
      Vec3 top = env_.body_pos(ref.name);
      top[2] += top_offset(ref);
      const double release = ref.shape == Shape::kBasket ? 0.02 : 0.006;
      const double pz = top[2] + hh + release + (gz - p[2]);
      const double px = top[0] + g.offset[0] + jit(0.003), py = top[1] + g.offset[1] + jit(0.003);
      const double carry = std::max(gz, pz) + (ref.shape == Shape::kBasket ? ref.size[2] + 0.04 : 0.06);
      keys.push_back({{gx, gy, gz + 0.06}, yaw, so100::kJawOpen, 2});
      keys.push_back({{gx, gy, gz}, yaw, so100::kJawOpen, 3});
      keys.push_back({{gx, gy, gz}, yaw, 0.0, 10});
      keys.push_back({{gx, gy, carry}, yaw, 0.0, 0});
      keys.push_back({{px, py, carry}, 0.0, 0.0, 2});
      keys.push_back({{px, py, pz}, 0.0, 0.0, 3});
      keys.push_back({{px, py, pz}, 0.0, so100::kJawOpen, 8});
      keys.push_back({{px, py, carry}, 0.0, so100::kJawOpen, 0});
    }
    // One Cartesian target per step: straight segments at about 0.12 m/s, then the holds.
    std::vector<std::array<double, 3>> targets;
    std::vector<double> yaws, grips;
    const double base[3] = {kSo100BaseX, 0.0, kTableZ};
    auto push = [&](const Vec3& p, double yaw, double grip) {
      targets.push_back({p[0] - base[0], p[1] - base[1], p[2] - base[2]});
      yaws.push_back(yaw);
      grips.push_back(grip);
    };
    for (size_t k = 1; k < keys.size(); ++k) {
      const Key &a = keys[k - 1], &b = keys[k];
      const double d = std::hypot(b.pos[0] - a.pos[0], b.pos[1] - a.pos[1], b.pos[2] - a.pos[2]);
      const int n = std::max(4, static_cast<int>(std::ceil(d / (0.12 / kControlHz))));
      for (int i = 1; i <= n; ++i) {
        const double s = 0.5 - 0.5 * std::cos(M_PI * i / n);  // ease in and out
        push({a.pos[0] + s * (b.pos[0] - a.pos[0]), a.pos[1] + s * (b.pos[1] - a.pos[1]),
              a.pos[2] + s * (b.pos[2] - a.pos[2])},
             a.yaw + s * (b.yaw - a.yaw), a.grip);
      }
      for (int i = 0; i < b.hold; ++i) push(b.pos, b.yaw, b.grip);
      grips.back() = b.grip;
    }
    so100::Joints q0;
    for (int i = 0; i < 5; ++i) q0[i] = obs.state[i];
    auto sol = so100::optimise_trajectory(targets, yaws, q0);
    plan_.clear();
    for (size_t t = 0; t < sol.q.size(); ++t) {
      std::vector<float> a(6);
      for (int i = 0; i < 5; ++i) a[i] = static_cast<float>(sol.q[t][i]);
      a[5] = static_cast<float>(grips[t]);
      plan_.push_back(a);
    }
    max_error_ = sol.max_pos_error;
  }

  const Env& env_;
  Rng rng_;
  std::vector<std::vector<float>> plan_;
  double max_error_ = 0;
};

}  // namespace

std::unique_ptr<Policy> make_so100_expert(const Env& env, uint64_t seed) {
  return std::make_unique<So100Expert>(env, seed);
}

}  // namespace rynn::sim
