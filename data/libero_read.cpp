// Reading LIBERO HDF5 files (layout in libero.h).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/check.h"
#include "data/hdf5_file.h"
#include "data/image.h"
#include "data/libero.h"

namespace rynn::data {

namespace fs = std::filesystem;

std::string instruction_from_file_name(const std::string& path) {
  std::string stem = fs::path(path).stem().string();
  const std::string suffix = "_demo";
  if (stem.size() > suffix.size() && stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) == 0)
    stem.resize(stem.size() - suffix.size());
  // Drop the leading scene tag (upper-case words such as LIVING_ROOM_SCENE2) used by libero_10 / libero_90.
  std::vector<std::string> words;
  size_t p = 0;
  while (p <= stem.size()) {
    size_t q = stem.find('_', p);
    if (q == std::string::npos) q = stem.size();
    if (q > p) words.push_back(stem.substr(p, q - p));
    p = q + 1;
  }
  size_t first = 0;
  auto upper = [](const std::string& w) {
    bool letter = false;
    for (char c : w) {
      if (std::islower(static_cast<unsigned char>(c))) return false;
      letter |= std::isupper(static_cast<unsigned char>(c)) != 0;
    }
    return letter;
  };
  while (first < words.size() && upper(words[first])) ++first;
  std::string out;
  for (size_t i = first; i < words.size(); ++i) out += (out.empty() ? "" : " ") + words[i];
  return out;
}

std::vector<std::string> libero_files(const std::string& path) {
  if (!fs::is_directory(path)) return {path};
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(path)) {
    auto ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".hdf5" || ext == ".h5")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw_error(path, ": no .hdf5 files in the directory");
  return files;
}

std::vector<Episode> read_libero(const std::string& path) { return read_libero(path, LiberoReadOptions{}); }

std::vector<Episode> read_libero(const std::string& path, const LiberoReadOptions& opt) {
  h5::File f = h5::File::open_read(path);
  if (!f.exists("data")) throw_error(path, ": /data: missing group (not a LIBERO file)");

  std::string instruction;
  if (auto pi = f.string_attr("data", "problem_info")) {
    nlohmann::json j = nlohmann::json::parse(*pi, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("language_instruction") || !j["language_instruction"].is_string())
      throw_error(path, ": /data attribute problem_info: not JSON with a language_instruction string");
    instruction = j["language_instruction"].get<std::string>();
  } else {
    instruction = instruction_from_file_name(path);
  }

  std::vector<std::pair<long, std::string>> demos;
  for (const auto& name : f.children("data")) {
    if (name.rfind("demo_", 0) != 0) continue;
    const std::string num = name.substr(5);
    if (num.empty() || num.size() > 9 || !std::all_of(num.begin(), num.end(), ::isdigit)) continue;
    demos.emplace_back(std::stol(num), name);
  }
  std::sort(demos.begin(), demos.end());
  if (demos.empty()) throw_error(path, ": /data: no demo_N groups");

  std::vector<Episode> out;
  for (const auto& [index, name] : demos) {
    const std::string g = "data/" + name;
    const std::string where = path + ": /" + g;
    Episode e;
    e.instruction = instruction;
    std::vector<hsize_t> shape;
    e.actions = f.read_float(g + "/actions", 2, &shape);
    e.length = int64_t(shape[0]);
    e.action_dim = int(shape[1]);
    if (e.length == 0) throw_error(where, "/actions: wrong shape: no frames");
    if (e.action_dim != 7) throw_error(where, "/actions: wrong shape: ", shape[1], " columns, expected 7");
    auto rows = [&](const std::string& dset, std::vector<hsize_t>& s, hsize_t cols) {
      if (s[0] != hsize_t(e.length) || (cols && s[1] != cols))
        throw_error(path, ": /", dset, ": wrong shape (", s[0], ",", s.size() > 1 ? s[1] : 0, "), expected (", e.length, ",",
                    cols, ")");
    };
    // 8-D state: ee_pos(3) + ee_ori(3) + gripper(2); older files may only have ee_states (6).
    const std::string obs = g + "/obs";
    std::vector<float> pos_ori, grip;
    if (f.exists(obs + "/ee_pos") || !f.exists(obs + "/ee_states")) {
      std::vector<hsize_t> s1, s2;
      auto pos = f.read_float(obs + "/ee_pos", 2, &s1);
      rows(obs + "/ee_pos", s1, 3);
      auto ori = f.read_float(obs + "/ee_ori", 2, &s2);
      rows(obs + "/ee_ori", s2, 3);
      pos_ori.resize(size_t(e.length) * 6);
      for (int64_t t = 0; t < e.length; ++t)
        for (int k = 0; k < 3; ++k) {
          pos_ori[t * 6 + k] = pos[t * 3 + k];
          pos_ori[t * 6 + 3 + k] = ori[t * 3 + k];
        }
    } else {
      std::vector<hsize_t> s;
      pos_ori = f.read_float(obs + "/ee_states", 2, &s);
      rows(obs + "/ee_states", s, 6);
    }
    grip = f.read_float(obs + "/gripper_states", 2, &shape);
    rows(obs + "/gripper_states", shape, 2);
    e.state_dim = 8;
    e.state.resize(size_t(e.length) * 8);
    for (int64_t t = 0; t < e.length; ++t) {
      std::copy_n(&pos_ori[t * 6], 6, &e.state[t * 8]);
      std::copy_n(&grip[t * 2], 2, &e.state[t * 8 + 6]);
    }
    if (f.exists(obs + "/joint_states")) {
      e.joint_states = f.read_float(obs + "/joint_states", 2, &shape);
      rows(obs + "/joint_states", shape, 0);
      e.joint_dim = int(shape[1]);
    }
    if (f.exists(g + "/states")) {
      e.sim_states = f.read_double(g + "/states", 2, &shape);
      rows(g + "/states", shape, 0);
      e.sim_state_dim = int(shape[1]);
      if (e.sim_state_dim == 0) e.sim_states.clear();
    }
    if (opt.images) {
      std::vector<hsize_t> sf, sw;
      e.front = f.read_u8(obs + "/agentview_rgb", 4, &sf);
      e.wrist = f.read_u8(obs + "/eye_in_hand_rgb", 4, &sw);
      if (sf[0] != hsize_t(e.length) || sf[3] != 3)
        throw_error(path, ": /", obs, "/agentview_rgb: wrong shape, expected (", e.length, ",H,W,3)");
      if (sw != sf) throw_error(path, ": /", obs, "/eye_in_hand_rgb: wrong shape, must match agentview_rgb");
      e.height = int(sf[1]);
      e.width = int(sf[2]);
      rotate180(&e.front, e.length, e.height, e.width);
      rotate180(&e.wrist, e.length, e.height, e.width);
    } else {
      auto sf = f.dims(obs + "/agentview_rgb");
      if (sf.size() == 4) {
        e.height = int(sf[1]);
        e.width = int(sf[2]);
      }
    }
    validate_episode(e, where);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace rynn::data
