#include "viewer/map_transform.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::viewer {

void MetricBounds::extend(const Eigen::Vector2d& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return;
  if (empty) {
    min = max = p;
    empty = false;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

void MetricBounds::extend(const MetricBounds& b) {
  if (b.empty) return;
  extend(b.min);
  extend(b.max);
}

bool MetricBounds::contains(const Eigen::Vector2d& p) const {
  return !empty && p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
}

MetricBounds MetricBounds::padded(double margin, double min_size) const {
  MetricBounds out = *this;
  if (empty) return out;
  out.min.array() -= margin;
  out.max.array() += margin;
  for (int k = 0; k < 2; ++k) {
    const double size = out.max[k] - out.min[k];
    if (size < min_size) {
      const double grow = 0.5 * (min_size - size);
      out.min[k] -= grow;
      out.max[k] += grow;
    }
  }
  return out;
}

MapTransform MapTransform::fit(const MetricBounds& bounds, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("map canvas " + std::to_string(width) + "x" +
                                std::to_string(height) + ": expected a positive size");
  }
  const Eigen::Vector2d size = bounds.max - bounds.min;
  if (bounds.empty || !(size.x() > 0.0) || !(size.y() > 0.0) || !std::isfinite(size.x()) ||
      !std::isfinite(size.y())) {
    throw std::invalid_argument("map bounds: expected a non-empty finite rectangle");
  }
  MapTransform t;
  t.width_ = width;
  t.height_ = height;
  t.scale_ = std::min(width / size.x(), height / size.y());
  t.x_min_ = bounds.min.x();
  t.y_max_ = bounds.max.y();
  t.offset_u_ = 0.5 * (width - t.scale_ * size.x());
  t.offset_v_ = 0.5 * (height - t.scale_ * size.y());
  return t;
}

MapTransform MapTransform::fromParameters(double scale, double x_min, double y_max, double offset_u,
                                          double offset_v, int width, int height) {
  if (!(scale > 0.0) || !std::isfinite(scale) || width <= 0 || height <= 0) {
    throw std::invalid_argument("map transform: scale " + std::to_string(scale) + ", canvas " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                ": expected a positive scale and size");
  }
  MapTransform t;
  t.scale_ = scale;
  t.x_min_ = x_min;
  t.y_max_ = y_max;
  t.offset_u_ = offset_u;
  t.offset_v_ = offset_v;
  t.width_ = width;
  t.height_ = height;
  return t;
}

cv::Point2d MapTransform::toPixel(const Eigen::Vector2d& p) const {
  return {offset_u_ + scale_ * (p.x() - x_min_), offset_v_ + scale_ * (y_max_ - p.y())};
}

cv::Point MapTransform::toPoint(const Eigen::Vector2d& p) const {
  // Far-away or non-finite points must not overflow int (OpenCV clips the rest).
  static constexpr double kLimit = 1.0e6;
  const cv::Point2d q = toPixel(p);
  auto clampCoord = [](double v) {
    if (!std::isfinite(v)) return -kLimit;
    return std::clamp(v, -kLimit, kLimit);
  };
  return {static_cast<int>(std::lround(clampCoord(q.x))),
          static_cast<int>(std::lround(clampCoord(q.y)))};
}

Eigen::Vector2d MapTransform::toWorld(const cv::Point2d& px) const {
  return {x_min_ + (px.x - offset_u_) / scale_, y_max_ - (px.y - offset_v_) / scale_};
}

MetricBounds MapTransform::visible() const {
  MetricBounds b;
  b.extend(toWorld({0.0, 0.0}));
  b.extend(toWorld({static_cast<double>(width_), static_cast<double>(height_)}));
  return b;
}

}  // namespace tether::viewer
