#pragma once
// The sub-pixel peak of a normalized-correlation map (cv::matchTemplate, CV_32F), shared by
// the learner's tracker and the localizer's matcher so both place a match the same way.

#include <Eigen/Core>
#include <algorithm>
#include <opencv2/core.hpp>

namespace tether::landmarks {

// The peak at `at` refined by a parabola through its neighbours in each axis (score coords).
inline Eigen::Vector2d subPixelPeak(const cv::Mat& score, const cv::Point& at) {
  const double best = score.at<float>(at.y, at.x);
  double du = 0.0, dv = 0.0;
  if (at.x > 0 && at.x + 1 < score.cols) {
    const double l = score.at<float>(at.y, at.x - 1), r = score.at<float>(at.y, at.x + 1);
    const double den = l - 2.0 * best + r;
    if (den < 0.0) du = std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
  }
  if (at.y > 0 && at.y + 1 < score.rows) {
    const double u = score.at<float>(at.y - 1, at.x), d = score.at<float>(at.y + 1, at.x);
    const double den = u - 2.0 * best + d;
    if (den < 0.0) dv = std::clamp(0.5 * (u - d) / den, -0.5, 0.5);
  }
  return {at.x + du, at.y + dv};
}

}  // namespace tether::landmarks
