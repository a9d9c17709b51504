#include "property/field_plot.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::property {
namespace {

uint8_t level(double v, double lo, double hi) {
  return static_cast<uint8_t>(std::clamp(hi > lo ? 255.0 * (v - lo) / (hi - lo) : 0.0, 0.0, 255.0));
}

cv::Scalar colourOf(uint8_t l) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(l)), c;
  cv::applyColorMap(one, c, cv::COLORMAP_VIRIDIS);
  const auto p = c.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
}

}  // namespace

cv::Mat fieldPlot(const FieldGrid& g, const std::vector<FieldSample>& samples, int k) {
  const int w = g.width(), h = g.height();
  double lo = g.mean.minCoeff(), hi = g.mean.maxCoeff();
  for (const auto& s : samples) {
    lo = std::min(lo, s.value);
    hi = std::max(hi, s.value);
  }
  const double sd_hi = g.sd.maxCoeff();
  cv::Mat mean_l(h, w, CV_8UC1), sd_l(h, w, CV_8UC1);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      mean_l.at<uint8_t>(h - 1 - iy, ix) = level(g.mean(iy, ix), lo, hi);
      sd_l.at<uint8_t>(h - 1 - iy, ix) = level(g.sd(iy, ix), 0.0, sd_hi);
    }
  }
  cv::Mat mean_c, sd_c;
  cv::applyColorMap(mean_l, mean_c, cv::COLORMAP_VIRIDIS);
  cv::cvtColor(sd_l, sd_c, cv::COLOR_GRAY2BGR);
  cv::resize(mean_c, mean_c, {w * k, h * k}, 0, 0, cv::INTER_NEAREST);
  cv::resize(sd_c, sd_c, {w * k, h * k}, 0, 0, cv::INTER_NEAREST);
  for (const auto& s : samples) {
    const Eigen::Vector2d c = (s.position - g.origin) / g.resolution * k;
    const cv::Point p(static_cast<int>(c.x()), h * k - 1 - static_cast<int>(c.y()));
    cv::circle(mean_c, p, 3, colourOf(level(s.value, lo, hi)), cv::FILLED);
    cv::circle(mean_c, p, 3, cv::Scalar(255, 255, 255), 1);
  }
  const int gap = 10, bar = 40;
  cv::Mat out(h * k + bar, 2 * w * k + gap, CV_8UC3, cv::Scalar(255, 255, 255));
  mean_c.copyTo(out(cv::Rect(0, 0, w * k, h * k)));
  sd_c.copyTo(out(cv::Rect(w * k + gap, 0, w * k, h * k)));
  // One line each: a narrow map has no room for both side by side.
  const auto text = [&](const std::string& s, int row) {
    cv::putText(out, s, {2, h * k + 16 * row}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0),
                1);
  };
  text(g.property + ": mean (left) " + cv::format("%.3g..%.3g", lo, hi) + " " + g.units, 1);
  text(cv::format("sd (right) 0..%.3g", sd_hi) + " " + g.units, 2);
  return out;
}

void saveFieldPlot(const FieldGrid& grid, const std::vector<FieldSample>& samples,
                   const std::string& png_path) {
  if (!cv::imwrite(png_path, fieldPlot(grid, samples))) {
    throw std::runtime_error("cannot write " + png_path);
  }
}

}  // namespace tether::property
