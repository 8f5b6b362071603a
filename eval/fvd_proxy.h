#pragma once
// fvd_proxy: the Frechet distance (eval/frechet.h) between per-clip feature vectors of two clip sets, with
// clip features from the fixed extractor of eval/features.h instead of I3D. Not comparable with FVD.
//
// Clip feature (kClipFeatureDim = 57 values), from the feature layers F_t of every frame t:
//   appearance, averaged over frames (36):
//     per scale s (3 x 8): spatial means of L, RG, BY; spatial std of L; mean Gabor energy
//                          sqrt(even^2 + odd^2) per orientation (4);
//     layout (12): means of L, RG, BY in the 2x2 quadrants of the coarsest layer;
//   motion, averaged over consecutive frame pairs (21):
//     per scale s (3 x 7): mean |F_{t+1} - F_t| of L, RG, BY; mean Gabor energy of the frame difference
//                          per orientation (Gabor is linear: the energy of dEven, dOdd).
// The std, energies and motion statistics enter as log(v + 1e-3): corruptions change them by factors, and
// in linear units their shifts drown in the between-scene variance of the colour means. The motion half
// is what makes frame shuffling, flicker and frame-wise noise visible (appearance statistics alone are
// blind to frame order). Clips need at least 2 frames (of at least 4x4 pixels).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "eval/features.h"
#include "eval/image.h"

namespace rynn::eval {

inline constexpr int kClipFeatureDim = 57;

// frames[t] = image_features(frame t) (default options: 3 layers). Fewer than 2 frames is a rynn::Error
// naming `what`.
Eigen::VectorXd clip_features(const std::vector<std::vector<FeatureMap>>& frames, const std::string& what);
Eigen::VectorXd clip_features(const Clip& clip, const std::string& what);

// Rows of `real` and `fake`: clip features. At least 2 clips each (rynn::Error naming the set).
double fvd_proxy(const Eigen::MatrixXd& real, const Eigen::MatrixXd& fake);
double fvd_proxy(const std::vector<Clip>& real, const std::vector<Clip>& fake);

}  // namespace rynn::eval
