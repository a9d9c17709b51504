#include "localization/sighting_overlay.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::localization {
namespace {

const cv::Scalar kWindow(0, 200, 255);  // BGR
const cv::Scalar kFound(0, 210, 0);
const cv::Scalar kMissed(0, 0, 255);
const cv::Scalar kText(255, 255, 255);

std::string header(const LocalizationResult& r) {
  char line[160];
  std::snprintf(line, sizeof line, "%s  %.3f m, %.3f m, %.1f deg  found %d/%d",
                r.accepted ? "accepted" : "REJECTED", r.pose.x, r.pose.y,
                common::rad2deg(r.pose.theta), r.landmarks_found, r.landmarks_in_view);
  return line;
}

}  // namespace

cv::Mat drawSightings(const cv::Mat& image, const LocalizationResult& r, int view, int scale) {
  if (image.empty()) throw std::invalid_argument("drawSightings: empty image");
  if (scale < 1) throw std::invalid_argument("drawSightings: scale " + std::to_string(scale));
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = image.clone();
  }
  cv::resize(bgr, bgr, cv::Size(), scale, scale, cv::INTER_NEAREST);
  // Pixel centres: the image's pixel u covers the drawing's scale u ... scale u + scale - 1.
  auto at = [&](const Eigen::Vector2d& uv) {
    return cv::Point(static_cast<int>(std::lround(scale * (uv.x() + 0.5) - 0.5)),
                     static_cast<int>(std::lround(scale * (uv.y() + 0.5) - 0.5)));
  };
  for (const LandmarkSighting& s : r.sightings) {
    if (s.view != view) continue;
    const cv::Point p = at(s.predicted);
    cv::circle(bgr, p, scale * s.radius_px, kWindow, 1, cv::LINE_AA);
    if (s.found) {
      const cv::Point q = at(s.at);
      cv::line(bgr, p, q, kFound, 1, cv::LINE_AA);
      cv::circle(bgr, q, scale + 1, kFound, cv::FILLED, cv::LINE_AA);
    } else {
      cv::drawMarker(bgr, p, kMissed, cv::MARKER_TILTED_CROSS, 4 * scale, 2, cv::LINE_AA);
    }
  }
  // The header in one line across the top, its font as large as fits (at most 0.4 per scale).
  const std::string text = header(r);
  double font = 0.4 * scale;
  int base = 0;
  cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
  if (size.width > bgr.cols - 4 * scale) {
    font *= static_cast<double>(bgr.cols - 4 * scale) / size.width;
    size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &base);
  }
  cv::rectangle(bgr, cv::Rect(0, 0, bgr.cols, size.height + base + 4 * scale), cv::Scalar(0, 0, 0),
                cv::FILLED);
  cv::putText(bgr, text, cv::Point(2 * scale, size.height + 2 * scale), cv::FONT_HERSHEY_SIMPLEX,
              font, r.accepted ? kText : kMissed, 1, cv::LINE_AA);
  return bgr;
}

}  // namespace tether::localization
