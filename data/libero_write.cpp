// Writing LIBERO HDF5 files (layout in libero.h), atomically.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "data/hdf5_file.h"
#include "data/image.h"
#include "data/libero.h"

namespace rynn::data {

namespace {

// Axis-angle (3) -> quaternion (x, y, z, w), robosuite's order.
void axis_angle_to_quat(const float* aa, double* q) {
  const double ang = std::sqrt(double(aa[0]) * aa[0] + double(aa[1]) * aa[1] + double(aa[2]) * aa[2]);
  if (ang < 1e-12) {
    q[0] = q[1] = q[2] = 0;
    q[3] = 1;
    return;
  }
  const double s = std::sin(ang / 2) / ang;
  q[0] = aa[0] * s;
  q[1] = aa[1] * s;
  q[2] = aa[2] * s;
  q[3] = std::cos(ang / 2);
}

std::vector<double> columns(const std::vector<float>& src, int64_t T, int dim, int from, int n) {
  std::vector<double> out(size_t(T) * n);
  for (int64_t t = 0; t < T; ++t)
    for (int k = 0; k < n; ++k) out[t * n + k] = src[t * dim + from + k];
  return out;
}

void write_demo(h5::File& f, const std::string& g, const Episode& e) {
  const hsize_t T = hsize_t(e.length);
  f.make_group(g);
  f.make_group(g + "/obs");
  std::vector<double> actions(e.actions.begin(), e.actions.end());
  f.write(g + "/actions", {T, hsize_t(e.action_dim)}, actions.data());
  f.write(g + "/states", {T, hsize_t(e.sim_states.empty() ? 0 : e.sim_state_dim)}, e.sim_states.data());
  std::vector<double> robot(size_t(T) * 9);
  for (hsize_t t = 0; t < T; ++t) {
    const float* s = &e.state[t * 8];
    robot[t * 9 + 0] = s[6];
    robot[t * 9 + 1] = s[7];
    for (int k = 0; k < 3; ++k) robot[t * 9 + 2 + k] = s[k];
    axis_angle_to_quat(s + 3, &robot[t * 9 + 5]);
  }
  f.write(g + "/robot_states", {T, 9}, robot.data());
  std::vector<uint8_t> flags(size_t(T), 0);
  flags.back() = 1;
  f.write(g + "/rewards", {T}, flags.data());
  f.write(g + "/dones", {T}, flags.data());
  f.set_attr(g, "num_samples", int64_t(T));
  f.set_attr(g, "model_file", std::string());
  std::vector<double> init(e.sim_states.begin(), e.sim_states.begin() + (e.sim_states.empty() ? 0 : e.sim_state_dim));
  f.set_attr(g, "init_state", init);

  const std::string o = g + "/obs";
  const hsize_t H = hsize_t(e.height), W = hsize_t(e.width);
  std::vector<uint8_t> img = e.front;
  rotate180(&img, e.length, e.height, e.width);  // upright -> OpenGL order, as LIBERO stores them
  f.write(o + "/agentview_rgb", {T, H, W, 3}, img.data());
  img = e.wrist;
  rotate180(&img, e.length, e.height, e.width);
  f.write(o + "/eye_in_hand_rgb", {T, H, W, 3}, img.data());
  f.write(o + "/gripper_states", {T, 2}, columns(e.state, e.length, 8, 6, 2).data());
  if (!e.joint_states.empty()) {
    f.write(o + "/joint_states", {T, hsize_t(e.joint_dim)}, std::vector<double>(e.joint_states.begin(), e.joint_states.end()).data());
  }
  f.write(o + "/ee_states", {T, 6}, columns(e.state, e.length, 8, 0, 6).data());
  f.write(o + "/ee_pos", {T, 3}, columns(e.state, e.length, 8, 0, 3).data());
  f.write(o + "/ee_ori", {T, 3}, columns(e.state, e.length, 8, 3, 3).data());
}

}  // namespace

void write_libero(const std::string& path, const std::vector<Episode>& demos, const LiberoWriteOptions& opt) {
  if (demos.empty()) throw_error(path, ": no demos to write");
  int64_t total = 0;
  for (size_t i = 0; i < demos.size(); ++i) {
    const Episode& e = demos[i];
    const std::string where = path + ": demo " + std::to_string(i);
    validate_episode(e, where);
    if (e.instruction != demos[0].instruction)
      throw_error(where, ": instruction: a LIBERO file holds one task (\"", demos[0].instruction, "\" vs \"", e.instruction, "\")");
    if (e.state_dim != 8) throw_error(where, ": state: LIBERO needs the 8-D state (ee_pos, ee_ori, gripper), got ", e.state_dim);
    if (e.action_dim != 7) throw_error(where, ": actions: LIBERO needs 7-D actions, got ", e.action_dim);
    if (e.front.empty() || e.height <= 0 || e.width <= 0) throw_error(where, ": front: LIBERO needs both camera images");
    total += e.length;
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    h5::File f = h5::File::create(tmp);
    f.make_group("data");
    nlohmann::json problem = {{"problem_name", opt.problem_name}, {"domain_name", "rynn"},
                              {"language_instruction", demos[0].instruction}};
    nlohmann::json env_args = {{"type", 1}, {"env_name", opt.env_name}, {"problem_name", opt.problem_name},
                               {"bddl_file", opt.bddl_file_name}, {"env_kwargs", nlohmann::json::object()}};
    f.set_attr("data", "env_name", opt.env_name);
    f.set_attr("data", "problem_info", problem.dump());
    f.set_attr("data", "bddl_file_name", opt.bddl_file_name);
    f.set_attr("data", "env_args", env_args.dump());
    f.set_attr("data", "macros_image_convention", std::string("opengl"));
    f.set_attr("data", "num_demos", int64_t(demos.size()));
    f.set_attr("data", "total", total);
    for (size_t i = 0; i < demos.size(); ++i) write_demo(f, "data/demo_" + std::to_string(i), demos[i]);
    f.close();
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw_error(path, ": cannot rename the finished file into place: ", ec.message());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace rynn::data
