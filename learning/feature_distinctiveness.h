#pragma once
// Whether a feature is distinctive in its own image: a periodic texture (tiles, a wallpaper, a
// picture tiled on a box) or a row of alike corners shows the same patch again elsewhere in
// view. Such a landmark is tracked well (its neighbourhood is unambiguous), but in a new image it
// matches equally well at a pose shifted by the period, and a map of them makes the localizer
// accept those aliased poses (on the lab's tiled box: 40 to 107 cm off, with high likelihood).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tether::learning {

// The highest normalized correlation (TM_CCOEFF_NORMED) of the (2 patch_half + 1)^2 patch at
// `uv` with the image anywhere at least `exclusion_px` (Chebyshev) from `uv`; -1 if the patch
// does not fit in the image or nothing lies outside the exclusion.
double selfSimilarity(const cv::Mat& gray, const Eigen::Vector2d& uv, int patch_half,
                      int exclusion_px);

}  // namespace tether::learning
