#pragma once
// One task of one suite: owns its MuJoCo model/data and renderer, resets to one of the task's 50 fixed
// initial states, steps at 20 Hz (25 physics steps of 2 ms), reports success and divergence.
#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/mujoco_util.h"
#include "sim/observation.h"
#include "sim/policy.h"
#include "sim/task.h"

namespace rynn::sim {

constexpr int kNumInitStates = 50;
constexpr int kSubsteps = 25;          // 500 Hz physics / 20 Hz control
constexpr double kControlHz = 20.0;

struct TaskInfo {
  std::string suite, name, instruction;
  int id = 0;
  int max_steps = 0;
  int action_dim = 7;
};

std::vector<std::string> suite_names();                 // "spatial","object","goal","long","so100_block",...
std::vector<TaskInfo> tasks(const std::string& suite);  // unknown suite -> rynn::Error naming the valid ones

class Renderer;
class OscController;

class Env {
 public:
  // res: square image size; 0 turns rendering off (observations then carry no images).
  static std::unique_ptr<Env> make(const std::string& suite, int task, int res = 128);
  ~Env();

  const TaskInfo& info() const { return info_; }
  const TaskDef& def() const { return def_; }
  Observation reset(int init_index);                   // 0..49: the fixed evaluation initial states
  // Training demos: initial state 50 + k, drawn like the others but never one of the 50 evaluation states.
  Observation reset_demo(int k);
  // Starts from a recorded sim state (as sim_state(), e.g. a demo's first state): neither an evaluation state
  // nor a demo index (init_index() is kNumInitStates). Throws rynn::Error on a size mismatch.
  Observation reset_state(const std::vector<double>& s);
  // Demo layouts (reset_demo) drawn from one seed for the whole suite (its first task's) instead of the task's
  // own: tasks of one scene start demo k from the same layout, so their first frames differ by nothing and only
  // the instruction tells them apart. The 50 evaluation states keep the task's seed.
  void share_demo_layouts() { shared_demo_layouts_ = true; }
  Observation step(const std::vector<float>& action);  // after divergence: no-op, returns the last obs
  Observation observe();                               // current observation (renders)
  bool success() const;
  // The first of the task's distractors that moved more than 2 cm on the table from its start (which fails the
  // trial, as in the SO100 with-distractor settings); empty when none did.
  std::string moved_distractor() const;
  bool diverged() const { return diverged_; }
  int t() const { return t_; }
  int init_index() const { return init_; }

  // Flattened state for LIBERO `states`: time, qpos (nq), qvel (nv).
  std::vector<double> sim_state() const;
  void set_sim_state(const std::vector<double>& s);  // throws rynn::Error on a size mismatch
  int sim_state_dim() const;
  std::vector<double> init_state(int init_index);      // the stored initial state i (as sim_state())
  std::string model_xml() const { return xml_; }

  // Privileged access for experts, tests and tools.
  const mjModel* model() const { return m_.get(); }
  const mjData* data() const { return d_.get(); }
  std::array<double, 3> body_pos(const std::string& body) const;
  std::array<double, 3> site_pos(const std::string& site) const;
  double body_yaw(const std::string& body) const;
  double joint_qpos(const std::string& joint) const;
  std::array<double, 3> eef_pos() const;
  std::array<double, 9> eef_mat() const;  // row-major world rotation of the grip site
  bool button_pressed(const std::string& name) const;
  std::array<double, 3> start_pos(const std::string& body) const;  // position at reset
  int res() const { return res_; }

 private:
  Env(TaskDef def, int id, int res);
  void layout(int init_index);   // places objects for initial state i (deterministic)
  Observation reset_to(const std::vector<double>& state, int index);
  void physics_step();           // one 2 ms step with the controller; detects divergence
  void check_latches();
  void fail(const std::string& why);

  TaskDef def_;
  TaskInfo info_;
  int res_;
  std::string xml_;
  ModelPtr m_;
  DataPtr d_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<OscController> osc_;
  std::vector<std::vector<double>> init_cache_;  // lazily computed initial states
  std::vector<std::string> latched_;             // buttons pressed so far this episode
  std::vector<std::array<double, 3>> start_;  // every object's position at reset (TaskDef order)
  std::vector<double> so_target_;                // SO100: current joint targets
  int cam_front_ = -1, cam_wrist_ = -1, grip_site_ = -1;
  int t_ = 0, init_ = -1;
  bool shared_demo_layouts_ = false;
  bool diverged_ = false;
  Observation last_;
};

// Scripted expert for env's task (waypoints from the privileged state, Gaussian action noise from seed).
std::unique_ptr<Policy> make_expert(const Env& env, uint64_t seed);

}  // namespace rynn::sim
