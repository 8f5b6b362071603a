// needs: data
// `rynn data inspect PATH`: JSON summary of a LIBERO file / directory of files, or a LeRobot dataset.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "data/lerobot.h"
#include "data/libero.h"
#include "data/preprocess.h"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json summarize(const std::string& format, const std::vector<rynn::data::Episode>& eps, const std::vector<std::string>& cameras) {
  std::vector<std::string> instructions;
  int64_t frames = 0;
  for (const auto& e : eps) {
    frames += e.length;
    if (std::find(instructions.begin(), instructions.end(), e.instruction) == instructions.end()) instructions.push_back(e.instruction);
  }
  auto st = rynn::data::action_stats(eps);
  return json{{"format", format},           {"episodes", eps.size()},  {"frames", frames},
              {"action_dim", eps[0].action_dim}, {"state_dim", eps[0].state_dim}, {"action_mean", st.mean},
              {"action_min", st.min},       {"action_max", st.max},    {"instructions", instructions},
              {"cameras", cameras}};
}

int run(const std::vector<std::string>& argv) {
  rynn::app::Args args("data inspect", argv, {});
  if (args.positional().size() != 1) rynn::throw_error("rynn data inspect: expected one PATH (see --help)");
  const std::string path = args.positional()[0];
  if (!fs::exists(path)) rynn::throw_error(path, ": no such file or directory");
  std::vector<rynn::data::Episode> eps;
  json out;
  if (fs::is_directory(path) && fs::exists(fs::path(path) / "meta/info.json")) {
    rynn::data::LerobotDataset ds(path);
    if (ds.num_episodes() == 0) rynn::throw_error(path, ": meta: no episodes");
    for (size_t i = 0; i < ds.num_episodes(); ++i) {
      eps.push_back(ds.episode(i, /*with_video=*/false));
      for (const auto& v : ds.video_files(i))
        if (!fs::is_regular_file(v)) rynn::throw_error(v, ": missing video file for episode ", ds.ref(i).index);
    }
    out = summarize("lerobot", eps, ds.cameras());
    out["version"] = ds.version();
    out["fps"] = ds.fps();
  } else {
    rynn::data::LiberoReadOptions opt;
    opt.images = false;
    for (const auto& f : rynn::data::libero_files(path)) {
      auto demos = rynn::data::read_libero(f, opt);
      eps.insert(eps.end(), std::make_move_iterator(demos.begin()), std::make_move_iterator(demos.end()));
    }
    out = summarize("libero", eps, {"agentview_rgb", "eye_in_hand_rgb"});
  }
  std::printf("%s\n", out.dump().c_str());
  return 0;
}

}  // namespace

RYNN_COMMAND("data inspect", "JSON summary of a LIBERO file/dir or LeRobot dataset",
             "usage: rynn data inspect PATH\n"
             "  PATH: a LIBERO .hdf5 file, a directory of them, or a LeRobot dataset directory (meta/info.json).\n"
             "  Prints {format, episodes, frames, action_dim, state_dim, action_mean, action_min, action_max,\n"
             "  instructions, cameras} (means over all frames of all episodes).",
             run);
