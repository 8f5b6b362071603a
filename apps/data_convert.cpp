// needs: data
// `rynn data convert SRC DST --to libero|lerobot`: between LIBERO HDF5 and LeRobot v2.1.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "data/lerobot.h"
#include "data/libero.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using rynn::data::Episode;

std::string file_name_for(const std::string& instruction) {
  std::string s;
  for (char c : instruction) s += (std::isalnum(static_cast<unsigned char>(c)) ? char(std::tolower(c)) : '_');
  return (s.empty() ? std::string("task") : s) + "_demo.hdf5";
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("data convert", argv, {"--to", "--fps", "--robot-type"});
  if (args.positional().size() != 2) rynn::throw_error("rynn data convert: expected SRC DST (see --help)");
  const std::string src = args.positional()[0], dst = args.positional()[1], to = args.require("--to");
  if (to != "libero" && to != "lerobot") rynn::throw_error("rynn data convert: --to: expected libero or lerobot, got ", to);
  if (!fs::exists(src)) rynn::throw_error(src, ": no such file or directory");
  if (fs::exists(dst)) rynn::throw_error(dst, ": already exists (refusing to overwrite)");

  std::vector<Episode> eps;
  double fps = 20;  // LIBERO control rate
  std::string robot = "panda";
  if (fs::is_directory(src) && fs::exists(fs::path(src) / "meta/info.json")) {
    rynn::data::LerobotDataset ds(src);
    for (size_t i = 0; i < ds.num_episodes(); ++i) eps.push_back(ds.episode(i));
    fps = ds.fps();
    robot = ds.robot_type();
  } else {
    for (const auto& f : rynn::data::libero_files(src)) {
      auto demos = rynn::data::read_libero(f);
      eps.insert(eps.end(), std::make_move_iterator(demos.begin()), std::make_move_iterator(demos.end()));
    }
  }
  if (eps.empty()) rynn::throw_error(src, ": no episodes");
  fps = args.get_double("--fps", fps);
  robot = args.get("--robot-type", robot);

  int64_t frames = 0;
  for (const auto& e : eps) frames += e.length;
  std::vector<std::string> files;
  if (to == "lerobot") {
    rynn::data::write_lerobot(dst, eps, fps, robot);
    files.push_back(dst);
  } else {
    for (const auto& e : eps)
      if (e.state_dim != 8 || e.action_dim != 7)
        rynn::throw_error(src, ": state/action: LIBERO needs the 8-D state and 7-D actions, the source has ", e.state_dim,
                          "-D state and ", e.action_dim, "-D actions");
    // One LIBERO file per instruction; DST is that file (one task) or a directory of them.
    std::map<std::string, std::vector<Episode>> by_task;
    std::vector<std::string> order;
    for (auto& e : eps) {
      if (!by_task.count(e.instruction)) order.push_back(e.instruction);
      by_task[e.instruction].push_back(std::move(e));
    }
    const std::string ext = fs::path(dst).extension().string();
    if (ext == ".hdf5" || ext == ".h5") {
      if (order.size() != 1) rynn::throw_error(dst, ": ", order.size(), " tasks in the source; give a directory as DST");
      rynn::data::write_libero(dst, by_task[order[0]], {});
      files.push_back(dst);
    } else {
      const fs::path tmp = dst + ".tmp." + std::to_string(::getpid());
      try {
        fs::create_directories(tmp);
        for (const auto& task : order) {
          rynn::data::write_libero((tmp / file_name_for(task)).string(), by_task[task], {});
          files.push_back((fs::path(dst) / file_name_for(task)).string());
        }
        fs::rename(tmp, dst);
      } catch (...) {
        std::error_code ec;
        fs::remove_all(tmp, ec);
        throw;
      }
    }
  }
  std::printf("%s\n", json{{"to", to}, {"dst", dst}, {"episodes", eps.size()}, {"frames", frames}, {"files", files}}.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("data convert", "convert between LIBERO HDF5 and LeRobot v2.1",
             "usage: rynn data convert SRC DST --to libero|lerobot [--fps F] [--robot-type NAME]\n"
             "  SRC: a LIBERO .hdf5 file or directory of them, or a LeRobot (v2.1 / v3.0) dataset directory.\n"
             "  DST must not exist. --to libero: DST.hdf5 for one task, else a directory with one file per task.\n"
             "  --to lerobot: a v2.1 dataset directory. Output is written to a temporary path and renamed.",
             run);
