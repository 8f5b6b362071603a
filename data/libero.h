#pragma once
// LIBERO HDF5 demo files (REFERENCE.md section 2), read and written through libhdf5.
// File layout:
//   /data                      attrs env_name, problem_info (JSON, language_instruction), bddl_file_name,
//                              env_args (JSON), num_demos, total, macros_image_convention ("opengl")
//   /data/demo_i/actions       (T,7) float64      /data/demo_i/states        (T,D) float64 flat sim state
//   /data/demo_i/robot_states  (T,9) float64 = gripper(2) + ee_pos(3) + ee_quat xyzw(4)
//   /data/demo_i/rewards, dones (T) uint8, last = 1;  attrs num_samples, model_file, init_state
//   /data/demo_i/obs/{agentview_rgb, eye_in_hand_rgb} (T,H,W,3) uint8, OpenGL order (bottom row first)
//   /data/demo_i/obs/{gripper_states (T,2), joint_states (T,7), ee_states (T,6), ee_pos (T,3), ee_ori (T,3)}
#include <string>
#include <vector>

#include "data/episode.h"

namespace rynn::data {

struct LiberoWriteOptions {
  std::string env_name, problem_name, bddl_file_name;
};

// Atomic: writes `path`.tmp.<pid> and renames it over `path` only when complete.
// All demos must share one instruction (LIBERO files hold one task) and have the 8-D state.
void write_libero(const std::string& path, const std::vector<Episode>& demos, const LiberoWriteOptions& opt);

struct LiberoReadOptions {
  bool images = true;  // false: skip the two image datasets (inspect, statistics)
};

// Demos in numeric order of their index (gaps allowed); arrays float32 or float64; images rotated to upright.
// Without /data attributes (OpenVLA "no-noops" files) the instruction comes from the file name.
std::vector<Episode> read_libero(const std::string& path);
std::vector<Episode> read_libero(const std::string& path, const LiberoReadOptions& opt);

// "LIVING_ROOM_SCENE2_put_the_bowl_on_the_plate_demo.hdf5" -> "put the bowl on the plate".
std::string instruction_from_file_name(const std::string& path);

// A LIBERO .hdf5 file, or every *.hdf5 / *.h5 file of a directory (sorted by name).
std::vector<std::string> libero_files(const std::string& path);

}  // namespace rynn::data
