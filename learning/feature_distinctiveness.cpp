#include "learning/feature_distinctiveness.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tether::learning {

double selfSimilarity(const cv::Mat& gray, const Eigen::Vector2d& uv, int patch_half,
                      int exclusion_px) {
  const int cx = static_cast<int>(std::lround(uv.x())), cy = static_cast<int>(std::lround(uv.y()));
  const int side = 2 * patch_half + 1;
  if (cx - patch_half < 0 || cy - patch_half < 0 || cx + patch_half >= gray.cols ||
      cy + patch_half >= gray.rows)
    return -1.0;
  const cv::Mat patch = gray(cv::Rect(cx - patch_half, cy - patch_half, side, side));
  cv::Mat score;
  cv::matchTemplate(gray, patch, score, cv::TM_CCOEFF_NORMED);
  // Score (x, y) is the patch centred at (x + patch_half, y + patch_half): blank the exclusion.
  const int x0 = std::max(0, cx - patch_half - exclusion_px);
  const int y0 = std::max(0, cy - patch_half - exclusion_px);
  const int x1 = std::min(score.cols, cx - patch_half + exclusion_px + 1);
  const int y1 = std::min(score.rows, cy - patch_half + exclusion_px + 1);
  if (x1 > x0 && y1 > y0) score(cv::Rect(x0, y0, x1 - x0, y1 - y0)).setTo(-2.0f);
  double best = -2.0;
  cv::minMaxLoc(score, nullptr, &best);
  // A flat patch correlates as NaN or 0 everywhere: no repetition to speak of.
  return std::isfinite(best) && best > -1.5 ? best : -1.0;
}

}  // namespace tether::learning
