// needs: eval
// rynn metrics frechet A.npy B.npy: Frechet distance between two feature matrices (N x D).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/command.h"
#include "core/check.h"
#include "eval/frechet.h"
#include "eval/npy.h"

RYNN_COMMAND("metrics frechet", "Frechet distance between two .npy feature matrices (N x D)",
             "usage: rynn metrics frechet A.npy B.npy\n\n"
             "A and B: 2-D float32 or float64 .npy arrays, one sample per row, the same number of columns D,\n"
             "at least 2 rows each. Prints {\"frechet\"}: |mu1-mu2|^2 + Tr(S1) + Tr(S2) - 2 Tr sqrt(S1^1/2 S2 S1^1/2)\n"
             "with S the sample covariance (N-1), computed in double with symmetric eigendecompositions.",
             [](const std::vector<std::string>& argv) -> int {
               rynn::app::Args args("metrics frechet", argv, {});
               const auto& pos = args.positional();
               if (pos.size() != 2)
                 rynn::throw_error("rynn metrics frechet: needs two .npy files A B, got ", pos.size(),
                                   " argument(s)");
               const auto a = rynn::eval::read_npy_matrix(pos[0]);
               const auto b = rynn::eval::read_npy_matrix(pos[1]);
               nlohmann::json j;
               j["frechet"] = rynn::eval::frechet_distance(a, pos[0], b, pos[1]);
               std::printf("%s\n", j.dump().c_str());
               return 0;
             });
