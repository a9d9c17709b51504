#include "experiments/experiment_facing_distance.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "experiments/experiment_positions.h"
#include "sim/geometry2d.h"

namespace tether::experiments {

double facingDistance(const sim::World& world, const common::Pose2& camera) {
  const Eigen::Vector2d o(camera.x, camera.y);
  const Eigen::Vector2d d(std::cos(camera.theta), std::sin(camera.theta));
  const double eye = world.explorer_camera.height_m;
  double best = std::numeric_limits<double>::infinity();
  auto hit = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    if (const auto t = sim::raySegment(o, d, a, b)) best = std::min(best, *t);
  };
  for (const auto& w : world.walls) {
    if (w.height >= eye) hit(w.a, w.b);
  }
  for (const auto& b : world.boxes) {
    if (b.height < eye) continue;
    const auto c = b.corners();
    for (size_t i = 0; i < c.size(); ++i) hit(c[i], c[(i + 1) % c.size()]);
  }
  return best;
}

const std::vector<double>& facingDistanceEdges() {
  // Under 1 m the explorer camera (60°, 0.35 m high) sees under 1.15 m of the wall's width
  // and only its lowest 0.8 m.
  static const std::vector<double> edges{1.0, 1.5, 2.5};
  return edges;
}

std::vector<FacingDistanceBand> byFacingDistance(const std::vector<PositionTrial>& trials,
                                                 const std::vector<double>& edges) {
  for (size_t i = 0; i < edges.size(); ++i) {
    if (!(edges[i] > (i ? edges[i - 1] : 0.0))) {
      throw std::invalid_argument("byFacingDistance: edges must be positive and increasing (edge " +
                                  std::to_string(i) + " = " + std::to_string(edges[i]) + ")");
    }
  }
  std::vector<FacingDistanceBand> bands(edges.size() + 1);
  for (size_t i = 0; i < bands.size(); ++i) {
    bands[i].from_m = i ? edges[i - 1] : 0.0;
    bands[i].to_m = i < edges.size() ? edges[i] : std::numeric_limits<double>::infinity();
  }
  std::vector<std::vector<common::Pose2>> est(bands.size()), ref(bands.size());
  for (const auto& t : trials) {
    size_t k = 0;
    while (k < edges.size() && t.facing_distance_m >= edges[k]) ++k;
    FacingDistanceBand& b = bands[k];
    ++b.views;
    b.rejections.count(t.vision, t.landmarks_at_truth);
    if (t.vision.accepted && t.tracker.explorer) {
      est[k].push_back(t.vision.pose);
      ref[k].push_back(t.tracker.explorer->pose);
    }
  }
  for (size_t k = 0; k < bands.size(); ++k) bands[k].vs_tracker = errorStats(est[k], ref[k]);
  return bands;
}

nlohmann::json toJson(const std::vector<FacingDistanceBand>& bands) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& b : bands) {
    nlohmann::json j = {{"from_m", b.from_m},
                        {"to_m", std::isfinite(b.to_m) ? nlohmann::json(b.to_m) : nlohmann::json()},
                        {"views", b.views},
                        {"vs_tracker", toJson(b.vs_tracker)}};
    j.update(toJson(b.rejections));
    a.push_back(j);
  }
  return a;
}

}  // namespace tether::experiments
