#include "sim/env.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/check.h"
#include "core/rng.h"
#include "sim/goals.h"
#include "sim/osc.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/so100.h"

namespace rynn::sim {

std::vector<std::string> suite_names() { return registered_suites(); }

std::vector<TaskInfo> tasks(const std::string& suite) {
  const auto& defs = suite_tasks(suite);
  std::vector<TaskInfo> out;
  for (size_t i = 0; i < defs.size(); ++i)
    out.push_back({defs[i].suite, defs[i].name, defs[i].instruction, static_cast<int>(i), defs[i].max_steps,
                   defs[i].robot == Robot::kPanda ? 7 : so100::kJoints});
  return out;
}

std::unique_ptr<Env> Env::make(const std::string& suite, int task, int res) {
  const auto& defs = suite_tasks(suite);
  if (task < 0 || task >= static_cast<int>(defs.size()))
    throw_error("sim suite '", suite, "' has tasks 0..", defs.size() - 1, ", got task ", task);
  if (res < 0 || res > 2048) throw_error("sim: image size ", res, " out of range (0..2048)");
  return std::unique_ptr<Env>(new Env(defs[task], task, res));
}

Env::Env(TaskDef def, int id, int res) : def_(std::move(def)), res_(res) {
  info_ = {def_.suite, def_.name, def_.instruction, id, def_.max_steps,
           def_.robot == Robot::kPanda ? 7 : so100::kJoints};
  xml_ = scene_xml(def_, res_ > 0 ? res_ : 64);
  m_ = load_model_xml(xml_, "sim scene " + def_.suite + "/" + def_.name);
  d_ = DataPtr(mj_makeData(m_.get()));
  if (res_ > 0) renderer_ = std::make_unique<Renderer>(m_.get(), res_, res_);
  if (def_.robot == Robot::kPanda) osc_ = std::make_unique<OscController>(m_.get());
  cam_front_ = camera_id(m_.get(), "agentview");
  cam_wrist_ = camera_id(m_.get(), "eye_in_hand");
  grip_site_ = site_id(m_.get(), "grip");
  init_cache_.resize(kNumInitStates);
}

Env::~Env() = default;

int Env::sim_state_dim() const { return 1 + m_->nq + m_->nv; }

std::vector<double> Env::sim_state() const {
  std::vector<double> s(sim_state_dim());
  s[0] = d_->time;
  std::copy(d_->qpos, d_->qpos + m_->nq, s.begin() + 1);
  std::copy(d_->qvel, d_->qvel + m_->nv, s.begin() + 1 + m_->nq);
  return s;
}

void Env::set_sim_state(const std::vector<double>& s) {
  if (static_cast<int>(s.size()) != sim_state_dim())
    throw_error("sim: state of ", def_.suite, "/", def_.name, " has ", sim_state_dim(), " values, got ", s.size());
  mj_resetData(m_.get(), d_.get());
  d_->time = s[0];
  std::copy(s.begin() + 1, s.begin() + 1 + m_->nq, d_->qpos);
  std::copy(s.begin() + 1 + m_->nq, s.end(), d_->qvel);
  mj_forward(m_.get(), d_.get());
}

namespace {
// Joint targets that hold the current robot pose: OSC goal at the current site pose / SO100 targets = qpos.
double yaw_of_quat(const double* q) {
  return std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
}
}  // namespace

void Env::layout(int init_index) {
  const uint64_t seed =
      init_index >= kNumInitStates && shared_demo_layouts_ ? suite_tasks(def_.suite)[0].seed : def_.seed;
  Rng rng(seed * 1000003ULL + static_cast<uint64_t>(init_index) * 7919ULL + 17);
  mjModel* m = m_.get();
  mjData* d = d_.get();
  mj_resetData(m, d);
  if (def_.robot == Robot::kPanda) {
    for (int i = 0; i < panda::kArmJoints; ++i)
      d->qpos[m->jnt_qposadr[joint_id(m, "panda_j" + std::to_string(i + 1))]] = panda::kHomeQpos[i];
    for (const char* f : {"panda_finger_l", "panda_finger_r"}) d->qpos[m->jnt_qposadr[joint_id(m, f)]] = panda::kFingerOpen;
  } else {
    for (int i = 0; i < so100::kJoints; ++i)
      d->qpos[m->jnt_qposadr[joint_id(m, std::string("so_") + so100::kMotorNames[i])]] = so100::kHomeQpos[i];
    d->qpos[m->jnt_qposadr[joint_id(m, "so_jaw_r")]] = so100::kHomeQpos[5];
  }
  // Slot permutation (Fisher-Yates with rynn::Rng).
  std::vector<int> perm(def_.slots.size());
  for (size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<int>(i);
  if (def_.shuffle_slots)
    for (int i = static_cast<int>(perm.size()) - 1; i > 0; --i) std::swap(perm[i], perm[rng.randint(i + 1)]);
  struct Placed { std::string name; double x, y, z, r; bool on_table; };
  std::vector<Placed> placed;
  for (const auto& o : def_.objects) {
    double x = o.xy[0], y = o.xy[1], z = kTableZ + half_height(o), yaw = o.yaw;
    if (!o.movable) {
      placed.push_back({o.name, x, y, z, footprint_radius(o), true});
      continue;
    }
    yaw += rng.uniform(-o.yaw_jitter, o.yaw_jitter);
    if (!o.on.empty()) {
      auto it = std::find_if(placed.begin(), placed.end(), [&](const Placed& p) { return p.name == o.on; });
      RYNN_CHECK(it != placed.end()) << o.name << " starts on " << o.on << ", which must come first";
      const ObjectDef& base = find_object(def_, o.on);
      x = it->x + rng.uniform(-0.004, 0.004);
      y = it->y + rng.uniform(-0.004, 0.004);
      z = it->z + top_offset(base) + half_height(o) + 0.001;
      placed.push_back({o.name, x, y, z, footprint_radius(o), false});
    } else {
      const double cx = o.slot >= 0 ? def_.slots[perm[o.slot % perm.size()]][0] : o.xy[0];
      const double cy = o.slot >= 0 ? def_.slots[perm[o.slot % perm.size()]][1] : o.xy[1];
      const double r = footprint_radius(o);
      for (int attempt = 0; attempt < 100; ++attempt) {
        x = cx + rng.uniform(-o.jitter, o.jitter);
        y = cy + rng.uniform(-o.jitter, o.jitter);
        bool clear = true;
        for (const auto& p : placed)
          if (p.on_table && std::hypot(p.x - x, p.y - y) < p.r + r + 0.012) clear = false;
        if (clear) break;
      }
      placed.push_back({o.name, x, y, z, r, true});
    }
    int j = joint_id(m, o.name + "_joint");
    double* q = d->qpos + m->jnt_qposadr[j];
    q[0] = x, q[1] = y, q[2] = z;
    q[3] = std::cos(yaw / 2), q[4] = 0, q[5] = 0, q[6] = std::sin(yaw / 2);
  }
  mj_forward(m, d);
  // Let the objects settle for 0.2 s with the robot holding its pose.
  latched_.clear();
  if (osc_) {
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    osc_->set_goal(d, zero);
    d->ctrl[actuator_id(m, "panda_grip_l")] = panda::kFingerOpen;
    d->ctrl[actuator_id(m, "panda_grip_r")] = panda::kFingerOpen;
  } else {
    for (int i = 0; i < so100::kJoints; ++i) d->ctrl[i] = so100::kHomeQpos[i];
  }
  diverged_ = false;
  for (int k = 0; k < 100; ++k) physics_step();
  mj_forward(m, d);
  RYNN_CHECK(!diverged_) << def_.suite << "/" << def_.name << " init " << init_index << " diverged while settling";
  for (int k = 0; k < m->nv; ++k) d->qvel[k] = 0;
  d->time = 0;
}

std::vector<double> Env::init_state(int i) {
  if (i < 0 || i >= kNumInitStates)
    throw_error("sim: initial state ", i, " out of range (", def_.suite, "/", def_.name, " has 0..",
                kNumInitStates - 1, ")");
  if (init_cache_[i].empty()) {
    layout(i);
    init_cache_[i] = sim_state();
  }
  return init_cache_[i];
}

Observation Env::reset(int init_index) { return reset_to(init_state(init_index), init_index); }

Observation Env::reset_demo(int k) {
  if (k < 0) throw_error("sim: demo initial state ", k, " must be >= 0");
  layout(kNumInitStates + k);
  return reset_to(sim_state(), kNumInitStates + k);
}

Observation Env::reset_state(const std::vector<double>& s) { return reset_to(s, kNumInitStates); }

Observation Env::reset_to(const std::vector<double>& s, int init_index) {
  set_sim_state(s);
  init_ = init_index;
  t_ = 0;
  diverged_ = false;
  latched_.clear();
  mjModel* m = m_.get();
  mjData* d = d_.get();
  if (osc_) {
    const double zero[6] = {0, 0, 0, 0, 0, 0};
    osc_->set_goal(d, zero);
    d->ctrl[actuator_id(m, "panda_grip_l")] = panda::kFingerOpen;
    d->ctrl[actuator_id(m, "panda_grip_r")] = panda::kFingerOpen;
  } else {
    so_target_.assign(so100::kJoints, 0.0);
    for (int i = 0; i < so100::kJoints; ++i) {
      so_target_[i] = d->qpos[m->jnt_qposadr[joint_id(m, std::string("so_") + so100::kMotorNames[i])]];
      d->ctrl[i] = so_target_[i];
    }
  }
  start_.clear();
  for (const auto& o : def_.objects) start_.push_back(body_pos(o.name));
  last_ = observe();
  return last_;
}

void Env::fail(const std::string& why) {
  if (diverged_) return;
  diverged_ = true;
  std::fprintf(stderr, "warning: sim: %s/%s init %d step %d: %s; the episode ends as a failure\n",
               def_.suite.c_str(), def_.name.c_str(), init_, t_, why.c_str());
}

void Env::physics_step() {
  mjModel* m = m_.get();
  mjData* d = d_.get();
  const int bad_before = d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
                         d->warning[mjWARN_BADQVEL].number;
  // Split step: kinematics and dynamics of the current state, then the controller, then integration.
  mj_step1(m, d);
  if (osc_) osc_->apply(m, d);
  mj_step2(m, d);
  const int bad_after = d->warning[mjWARN_BADQACC].number + d->warning[mjWARN_BADQPOS].number +
                        d->warning[mjWARN_BADQVEL].number;
  bool finite = true;
  for (int i = 0; i < m->nq && finite; ++i) finite = std::isfinite(d->qpos[i]) && std::abs(d->qpos[i]) < 1e6;
  for (int i = 0; i < m->nv && finite; ++i) finite = std::isfinite(d->qvel[i]) && std::abs(d->qvel[i]) < 1e4;
  if (bad_after > bad_before || !finite) fail("simulation diverged (non-finite or exploding state)");
}

void Env::check_latches() {
  for (const auto& g : def_.goals)
    if (g.kind == Goal::kButtonPressed && joint_qpos(g.ref + "_press") < -0.008 &&
        std::find(latched_.begin(), latched_.end(), g.ref) == latched_.end())
      latched_.push_back(g.ref);
}

Observation Env::step(const std::vector<float>& action) {
  if (diverged_) return last_;
  mjModel* m = m_.get();
  mjData* d = d_.get();
  for (float a : action)
    if (!std::isfinite(a)) {
      fail("non-finite action");
      return last_;
    }
  if (osc_) {
    if (action.size() != 7) throw_error("sim: ", def_.suite, " actions have 7 values, got ", action.size());
    double a[7];
    for (int k = 0; k < 7; ++k) a[k] = std::clamp(static_cast<double>(action[k]), -1.0, 1.0);
    osc_->set_goal(d, a);
    const double target = panda::kFingerOpen * (1.0 - a[6]) / 2.0;
    d->ctrl[actuator_id(m, "panda_grip_l")] = target;
    d->ctrl[actuator_id(m, "panda_grip_r")] = target;
  } else {
    if (action.size() != so100::kJoints)
      throw_error("sim: ", def_.suite, " actions have ", so100::kJoints, " joint targets, got ", action.size());
    for (int k = 0; k < so100::kJoints; ++k) d->ctrl[k] = std::clamp(static_cast<double>(action[k]), so100::kLo[k], so100::kHi[k]);
  }
  for (int k = 0; k < kSubsteps && !diverged_; ++k) physics_step();
  ++t_;
  if (diverged_) return last_;
  mj_forward(m, d);  // positions of bodies and sites for the integrated state (mj_step2 leaves them one step old)
  check_latches();
  last_ = observe();
  return last_;
}

Observation Env::observe() {
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  Observation o;
  if (osc_) {
    auto p = eef_pos();
    double quat[4], aa[3];
    mju_mat2Quat(quat, d->site_xmat + 9 * grip_site_);
    if (quat[0] < 0)
      for (double& q : quat) q = -q;
    mju_quat2Vel(aa, quat, 1.0);
    o.state = {float(p[0]), float(p[1]), float(p[2]), float(aa[0]), float(aa[1]), float(aa[2]),
               float(joint_qpos("panda_finger_l")), float(-joint_qpos("panda_finger_r"))};
    for (int i = 0; i < panda::kArmJoints; ++i)
      o.joint_states.push_back(float(joint_qpos("panda_j" + std::to_string(i + 1))));
  } else {
    for (int i = 0; i < so100::kJoints; ++i) {
      float q = float(joint_qpos(std::string("so_") + so100::kMotorNames[i]));
      o.state.push_back(q);
      if (i < 5) o.joint_states.push_back(q);
    }
  }
  if (renderer_) {
    o.height = o.width = res_;
    o.front.resize(static_cast<size_t>(res_) * res_ * 3);
    o.wrist.resize(o.front.size());
    renderer_->render(m, d, cam_front_, o.front.data());
    renderer_->render(m, d, cam_wrist_, o.wrist.data());
  }
  return o;
}

bool Env::success() const {
  if (diverged_ || init_ < 0) return false;
  if (!moved_distractor().empty()) return false;
  for (const auto& g : def_.goals)
    if (!goal_met(*this, g)) return false;
  return true;
}

std::string Env::moved_distractor() const {
  for (const auto& n : def_.distractors) {
    auto p = body_pos(n), p0 = start_pos(n);
    if (std::hypot(p[0] - p0[0], p[1] - p0[1]) > 0.02) return n;
  }
  return {};
}

std::array<double, 3> Env::body_pos(const std::string& b) const {
  const double* p = d_->xpos + 3 * body_id(m_.get(), b);
  return {p[0], p[1], p[2]};
}
std::array<double, 3> Env::site_pos(const std::string& s) const {
  const double* p = d_->site_xpos + 3 * site_id(m_.get(), s);
  return {p[0], p[1], p[2]};
}
double Env::body_yaw(const std::string& b) const { return yaw_of_quat(d_->xquat + 4 * body_id(m_.get(), b)); }
double Env::joint_qpos(const std::string& j) const { return d_->qpos[m_->jnt_qposadr[joint_id(m_.get(), j)]]; }
std::array<double, 3> Env::eef_pos() const {
  const double* p = d_->site_xpos + 3 * grip_site_;
  return {p[0], p[1], p[2]};
}
std::array<double, 9> Env::eef_mat() const {
  std::array<double, 9> r;
  std::copy(d_->site_xmat + 9 * grip_site_, d_->site_xmat + 9 * grip_site_ + 9, r.begin());
  return r;
}
std::array<double, 3> Env::start_pos(const std::string& b) const {
  for (size_t i = 0; i < def_.objects.size() && i < start_.size(); ++i)
    if (def_.objects[i].name == b) return start_[i];
  RYNN_CHECK(false) << "no start position of '" << b << "' (reset first)";
  return {};
}
bool Env::button_pressed(const std::string& n) const {
  return std::find(latched_.begin(), latched_.end(), n) != latched_.end();
}

}  // namespace rynn::sim
