#include "sim/top_down_map.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace tether::sim {

MapTransform mapTransformFor(const World& world, double px_per_m, int margin) {
  const auto [lo, hi] = world.bounds();
  MapTransform t;
  t.x_min = lo.x();
  t.y_max = hi.y();
  t.px_per_m = px_per_m;
  t.margin = margin;
  t.width = static_cast<int>(std::ceil((hi.x() - lo.x()) * px_per_m)) + 2 * margin + 1;
  t.height = static_cast<int>(std::ceil((hi.y() - lo.y()) * px_per_m)) + 2 * margin + 1;
  return t;
}

void drawPose(cv::Mat& img, const MapTransform& t, const common::Pose2& pose, double radius_m,
              const cv::Scalar& color, int thickness) {
  const cv::Point c = t.point(pose.translation());
  const int r = std::max(2, static_cast<int>(std::lround(radius_m * t.px_per_m)));
  cv::circle(img, c, r, color, thickness, cv::LINE_AA);
  const Eigen::Vector2d tip =
      pose.translation() +
      radius_m * 1.6 * Eigen::Vector2d(std::cos(pose.theta), std::sin(pose.theta));
  cv::line(img, c, t.point(tip), color, thickness, cv::LINE_AA);
}

cv::Mat drawTopDownMap(const World& world, const MapTransform& t, const MapStyle& style) {
  cv::Mat img(t.height, t.width, CV_8UC3, cv::Scalar(255, 255, 255));
  if (style.rooms) {
    for (std::size_t i = 0; i < world.rooms.size(); ++i) {
      std::vector<cv::Point> poly;
      for (const auto& p : world.rooms[i].polygon) poly.push_back(t.point(p));
      const cv::Scalar fill = i % 2 ? cv::Scalar(235, 245, 235) : cv::Scalar(235, 240, 250);
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, fill, cv::LINE_AA);
    }
  }
  if (style.hazards) {
    for (const auto& h : world.hazards) {
      cv::line(img, t.point(h.a), t.point(h.b), cv::Scalar(0, 0, 220), 2, cv::LINE_AA);
    }
  }
  if (style.boxes) {
    for (const auto& b : world.boxes) {
      std::vector<cv::Point> poly;
      for (const auto& p : b.corners()) poly.push_back(t.point(p));
      cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(90, 130, 170),
                   cv::LINE_AA);
      cv::polylines(img, poly, true, cv::Scalar(40, 60, 90), 1, cv::LINE_AA);
    }
  }
  if (style.walls) {
    const int th = std::max(2, static_cast<int>(std::lround(0.05 * t.px_per_m)));
    for (const auto& w : world.walls) {
      const cv::Scalar c = w.texture.empty() ? cv::Scalar(0, 0, 0) : cv::Scalar(80, 80, 80);
      cv::line(img, t.point(w.a), t.point(w.b), c, th, cv::LINE_AA);
      if (!style.posters) continue;
      const Eigen::Vector2d dir = (w.b - w.a).normalized();
      for (const auto& p : w.posters) {
        cv::line(img, t.point(w.a + dir * p.at), t.point(w.a + dir * (p.at + p.width)),
                 cv::Scalar(200, 120, 0), th + 2, cv::LINE_AA);
      }
    }
  }
  if (style.doorways) {
    for (const auto& d : world.doorways) {
      cv::circle(img, t.point(d.center), std::max(3, static_cast<int>(0.5 * d.width * t.px_per_m)),
                 cv::Scalar(0, 170, 0), 1, cv::LINE_AA);
    }
  }
  if (style.base_stations) {
    for (std::size_t i = 0; i < world.rooms.size(); ++i) {
      const auto& s = world.rooms[i].base_station;
      const double r = 0.18;
      std::vector<cv::Point> tri;
      for (double a : {0.0, 2.4, -2.4}) {
        tri.push_back(t.point(s.translation() +
                              r * Eigen::Vector2d(std::cos(s.theta + a), std::sin(s.theta + a))));
      }
      cv::polylines(img, tri, true, cv::Scalar(200, 60, 0), 2, cv::LINE_AA);
      if (style.labels) {
        cv::putText(img, std::to_string(i + 1),
                    t.point(s.translation() + Eigen::Vector2d(0.2, 0.2)), cv::FONT_HERSHEY_SIMPLEX,
                    0.45, cv::Scalar(200, 60, 0), 1, cv::LINE_AA);
      }
    }
  }
  if (style.labels) {
    for (const auto& r : world.rooms) {
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& p : r.polygon) c += p;
      c /= static_cast<double>(r.polygon.size());
      cv::putText(img, r.name, t.point(c), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    }
  }
  if (style.starts) {
    drawPose(img, t, world.base_start, world.base.radius, cv::Scalar(200, 60, 0));
    drawPose(img, t, world.explorer_start, world.explorer.radius, cv::Scalar(0, 120, 255));
  }
  return img;
}

}  // namespace tether::sim
