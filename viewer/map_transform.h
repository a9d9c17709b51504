#pragma once
// The metres -> pixels transform of the top-down map. The world frame is DESIGN.md's (x right,
// y up on the floor plan); the image has u right and v down, so
//   u = offset_u + scale * (x - x_min)
//   v = offset_v + scale * (y_max - y)
// with `scale` in px/m, the same along both axes. fit() chooses scale and offsets so that the
// metric rectangle [x_min, x_max] x [y_min, y_max] is centred in a canvas of width x height
// pixels and as large as it fits.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tether::viewer {

struct MetricBounds {
  Eigen::Vector2d min{0.0, 0.0};
  Eigen::Vector2d max{0.0, 0.0};
  bool empty = true;

  void extend(const Eigen::Vector2d& p);
  void extend(const MetricBounds& b);
  bool contains(const Eigen::Vector2d& p) const;
  // Grown by `margin` metres on every side and to at least `min_size` metres along each axis
  // (about the centre).
  MetricBounds padded(double margin, double min_size) const;
};

class MapTransform {
 public:
  MapTransform() = default;
  // Throws std::invalid_argument when the bounds are empty or degenerate or the canvas is empty.
  static MapTransform fit(const MetricBounds& bounds, int width, int height);
  // The transform with the given parameters (see the formula above).
  static MapTransform fromParameters(double scale, double x_min, double y_max, double offset_u,
                                     double offset_v, int width, int height);

  double scale() const { return scale_; }  // px/m
  double xMin() const { return x_min_; }
  double yMax() const { return y_max_; }
  double offsetU() const { return offset_u_; }
  double offsetV() const { return offset_v_; }
  int width() const { return width_; }
  int height() const { return height_; }

  // Sub-pixel image position of a world point.
  cv::Point2d toPixel(const Eigen::Vector2d& p) const;
  cv::Point2d toPixel(double x, double y) const { return toPixel(Eigen::Vector2d(x, y)); }
  // Integer position for drawing, clamped to a safe range (far outside points stay outside).
  cv::Point toPoint(const Eigen::Vector2d& p) const;
  cv::Point toPoint(double x, double y) const { return toPoint(Eigen::Vector2d(x, y)); }
  Eigen::Vector2d toWorld(const cv::Point2d& px) const;
  // The metric rectangle the canvas shows.
  MetricBounds visible() const;

 private:
  double scale_ = 100.0;
  double x_min_ = 0.0, y_max_ = 0.0;
  double offset_u_ = 0.0, offset_v_ = 0.0;
  int width_ = 0, height_ = 0;
};

}  // namespace tether::viewer
