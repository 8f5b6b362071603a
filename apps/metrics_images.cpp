// needs: eval
// rynn metrics images A B: PSNR, SSIM and lpips_proxy between two images (8-bit RGB scaled to [0, 1]).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "eval/image.h"
#include "eval/lpips_proxy.h"
#include "eval/psnr.h"
#include "eval/ssim.h"

RYNN_COMMAND("metrics images", "PSNR, SSIM and lpips_proxy between two images",
             "usage: rynn metrics images A.png B.png\n\n"
             "Prints {\"psnr\", \"ssim\", \"lpips_proxy\"} for two images of the same size (8-bit RGB scaled to\n"
             "[0, 1]; grey is replicated to RGB, alpha dropped).\n"
             "  psnr         10 log10(1 / MSE), capped at 100 dB for identical images\n"
             "  ssim         Gaussian 11 / sigma 1.5, valid windows, population variance, channel mean\n"
             "               (equals skimage structural_similarity(..., gaussian_weights=True))\n"
             "  lpips_proxy  LPIPS formula over a fixed colour + Gabor filter bank (3 scales, uniform weights);\n"
             "               not comparable with published LPIPS",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("metrics images", argv, {});
               const auto& pos = args.positional();
               if (pos.size() != 2)
                 rynn::throw_error("rynn metrics images: needs two images A B, got ", pos.size(), " argument(s)");
               const auto a = rynn::eval::load_image(pos[0]);
               const auto b = rynn::eval::load_image(pos[1]);
               rynn::eval::check_same_size(a, pos[0], b, pos[1]);
               const int win = 2 * rynn::eval::ssim_radius() + 1;
               if (a.h < win || a.w < win)
                 rynn::throw_error(pos[0], ": image is ", a.size_str(), ", smaller than the ", win, "x", win,
                                   " SSIM window");
               nlohmann::json j;
               j["psnr"] = rynn::eval::psnr(a, b);
               j["ssim"] = rynn::eval::ssim(a, b);
               j["lpips_proxy"] = rynn::eval::lpips_proxy(a, b);
               std::printf("%s\n", j.dump().c_str());
               return 0;
             });
