// needs: eval
// rynn metrics videos --real DIR --fake DIR: world-model video metrics over videos paired by name.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "eval/video_metrics.h"

RYNN_COMMAND("metrics videos", "PSNR, SSIM, lpips_proxy and fvd_proxy between two sets of videos",
             "usage: rynn metrics videos --real DIR --fake DIR\n\n"
             "Each DIR holds videos: .mp4 files or folders of .png frames (frames in file-name order), paired\n"
             "by name without extension (real/ep0.mp4 with fake/ep0.mp4 or fake/ep0/). Paired videos must\n"
             "have the same frame count and size. Prints {\"psnr\", \"ssim\", \"lpips_proxy\", \"fvd_proxy\", \"n\"}:\n"
             "psnr/ssim/lpips_proxy per frame averaged over all frames (see rynn metrics images --help);\n"
             "fvd_proxy = Frechet distance between per-video features of the two sets (appearance and motion\n"
             "statistics of a fixed filter bank; not comparable with published FVD; needs n >= 2 and depends\n"
             "on n, so compare at the same n); n = number of video pairs.",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("metrics videos", argv, {"--real", "--fake"});
               if (!args.positional().empty())
                 rynn::throw_error("rynn metrics videos: unexpected argument '", args.positional()[0],
                                   "' (use --real DIR --fake DIR)");
               const auto m = rynn::eval::compare_video_dirs(args.require("--real"), args.require("--fake"));
               nlohmann::json j;
               j["psnr"] = m.psnr;
               j["ssim"] = m.ssim;
               j["lpips_proxy"] = m.lpips_proxy;
               j["fvd_proxy"] = m.fvd_proxy;
               j["n"] = m.n;
               std::printf("%s\n", j.dump().c_str());
               return 0;
             });
