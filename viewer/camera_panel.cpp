#include "viewer/camera_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "common/angle.h"
#include "viewer/draw_style.h"

namespace tether::viewer {

std::optional<double> bearingColumn(const CameraFrame& frame, double bearing) {
  if (!(frame.fx > 0.0)) return std::nullopt;
  const double b = common::wrapAngle(bearing - frame.pan);
  if (std::abs(b) >= 0.5 * common::kPi - 1e-6) return std::nullopt;
  return frame.cx - frame.fx * std::tan(b);
}

namespace {
constexpr int kTitleHeight = 18;  // px
}

cv::Rect cameraImageRect(const cv::Rect& area, const cv::Size& image) {
  const int avail_h = area.height - kTitleHeight;
  if (image.width <= 0 || image.height <= 0 || avail_h <= 0)
    return {area.x, area.y + kTitleHeight, 0, 0};
  const double s = std::min(static_cast<double>(area.width) / image.width,
                            static_cast<double>(avail_h) / image.height);
  const int w = std::max(1, static_cast<int>(image.width * s));
  const int h = std::max(1, static_cast<int>(image.height * s));
  return {area.x + (area.width - w) / 2, area.y + kTitleHeight, w, h};
}

void drawCameraPanel(cv::Mat& canvas, const cv::Rect& area, const std::string& title,
                     const std::optional<CameraFrame>& frame, int64_t now_utime,
                     const std::optional<HelixMark>& helix) {
  cv::Mat box = canvas(area);
  box.setTo(style::kPanel);
  char text[160];
  if (frame) {
    std::snprintf(text, sizeof text, "%s%s  (%.1f s ago)", title.c_str(),
                  frame->from_capture ? " [capture]" : "",
                  1e-6 * static_cast<double>(std::max<int64_t>(0, now_utime - frame->utime)));
  } else {
    std::snprintf(text, sizeof text, "%s", title.c_str());
  }
  cv::putText(box, text, cv::Point(4, 13), style::kFont, style::kFontScale, style::kText, 1,
              cv::LINE_AA);
  const cv::Rect image_area(0, kTitleHeight, area.width, area.height - kTitleHeight);
  if (!frame || frame->gray.empty()) {
    cv::rectangle(box, image_area, cv::Scalar(200, 200, 200), cv::FILLED);
    cv::putText(box, "no image",
                cv::Point(image_area.width / 2 - 30, image_area.y + image_area.height / 2),
                style::kFont, 0.5, style::kText, 1, cv::LINE_AA);
    return;
  }
  const cv::Rect placed = cameraImageRect(area, frame->gray.size());
  const cv::Rect dst(placed.x - area.x, placed.y - area.y, placed.width, placed.height);
  const double s = static_cast<double>(dst.width) / frame->gray.cols;
  cv::Mat scaled, bgr;
  cv::resize(frame->gray, scaled, dst.size(), 0, 0, cv::INTER_AREA);
  cv::cvtColor(scaled, bgr, cv::COLOR_GRAY2BGR);
  bgr.copyTo(box(dst));
  if (helix) {
    if (const auto u = bearingColumn(*frame, helix->bearing)) {
      const int x = dst.x + static_cast<int>(std::lround((*u + 0.5) * s - 0.5));
      if (x >= dst.x && x < dst.x + dst.width) {
        cv::line(box, cv::Point(x, dst.y), cv::Point(x, dst.y + dst.height - 1), style::kHelix, 2);
        std::snprintf(text, sizeof text, "helix %.2f m", helix->rho);
        const int tx = std::min(x + 4, dst.x + dst.width - 90);
        cv::putText(box, text, cv::Point(tx, dst.y + 14), style::kFont, style::kFontScale,
                    style::kHelix, 1, cv::LINE_AA);
      }
    }
  }
}

}  // namespace tether::viewer
