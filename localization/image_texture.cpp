#include "localization/image_texture.h"

#include <stdexcept>
#include <string>

namespace tether::localization {

double texturedFraction(const cv::Mat& edges, double min_gradient) {
  if (edges.empty() || edges.type() != CV_32FC1) {
    throw std::invalid_argument("texturedFraction: expected a non-empty CV_32F edge map");
  }
  if (!(min_gradient >= 0.0)) {
    throw std::invalid_argument("texturedFraction: min_gradient " + std::to_string(min_gradient) +
                                " is negative");
  }
  const int on = cv::countNonZero(edges >= static_cast<float>(min_gradient));
  return static_cast<double>(on) / static_cast<double>(edges.total());
}

}  // namespace tether::localization
