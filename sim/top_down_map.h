#pragma once
// Top-down drawing of a World (BGR cv::Mat), reused by the planner, the session report and
// the viewer. The metres -> pixel transform is
//     u = margin + (x - x_min) * px_per_m,   v = margin + (y_max - y) * px_per_m
// (image rows grow downwards while world y grows upwards), with (x_min, y_max) the world's
// bounds corner; pixel (u, v) is the centre of the pixel at column u, row v.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "common/pose2.h"
#include "sim/world.h"

namespace tether::sim {

struct MapTransform {
  double x_min = 0.0, y_max = 0.0;  // world corner at the margin's inner corner
  double px_per_m = 50.0;
  int margin = 20;            // px
  int width = 0, height = 0;  // image size, px

  Eigen::Vector2d toPixel(const Eigen::Vector2d& w) const {
    return {margin + (w.x() - x_min) * px_per_m, margin + (y_max - w.y()) * px_per_m};
  }
  Eigen::Vector2d toWorld(const Eigen::Vector2d& px) const {
    return {x_min + (px.x() - margin) / px_per_m, y_max - (px.y() - margin) / px_per_m};
  }
  cv::Point point(const Eigen::Vector2d& w) const {
    const Eigen::Vector2d p = toPixel(w);
    return {static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y()))};
  }
};

// The transform covering the world's bounds at px_per_m with a margin.
MapTransform mapTransformFor(const World& world, double px_per_m = 50.0, int margin = 20);

struct MapStyle {
  bool rooms = true, walls = true, posters = true, boxes = true, hazards = true;
  bool doorways = true, base_stations = true, starts = true, labels = true;
};

// The world drawn on a white canvas of t.width x t.height: room floors (light, labelled),
// walls (textured dark grey, plain black), posters (blue ticks), boxes (brown), hazards (red),
// doorways (green), base stations (blue triangles numbered in mapping order), start poses.
cv::Mat drawTopDownMap(const World& world, const MapTransform& t, const MapStyle& style = {});

// A robot pose as a circle with a heading tick.
void drawPose(cv::Mat& img, const MapTransform& t, const common::Pose2& pose, double radius_m,
              const cv::Scalar& color, int thickness = 2);

}  // namespace tether::sim
