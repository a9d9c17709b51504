#pragma once
// The top-down map of a session: the world (drawn by sim::drawTopDownMap when a world is
// given), the plan, the laser scan, tracks, captures, the tracker's ray and the two robots with
// their 2-sigma covariance ellipses, and a legend strip at the bottom.
//
// The map canvas is width x height pixels; its top width x (height - kLegendHeight) pixels show
// the floor under transform() (map_transform.h). The view is, in order of preference: fixed
// `bounds`; the world's bounds (then transform() equals sim::mapTransformFor(world, scale, 20)
// shifted to centre it); or fitted to what has been seen (plan, poses, tracks, laser points),
// refitted when a pose or waypoint leaves it.

#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "sim/world.h"
#include "viewer/map_transform.h"
#include "viewer/view_state.h"

namespace tether::viewer {

struct MapOptions {
  int width = 860;                     // px
  int height = 760;                    // px, including the legend strip
  std::optional<MetricBounds> bounds;  // fixed view, metres
  double margin_m = 0.5;       // refit when content comes this close to the edge; fit with twice it
  double min_size_m = 3.0;     // smallest fitted view
  double base_radius_m = 0.2;  // drawn body radii (the world's robot specs when given)
  double explorer_radius_m = 0.2;
};

class MapRenderer {
 public:
  static constexpr int kLegendHeight = 36;  // px
  static constexpr int kWorldMargin = 20;   // px, sim::MapTransform margin

  // Throws std::invalid_argument for a canvas too small to draw on.
  explicit MapRenderer(MapOptions options, std::shared_ptr<const sim::World> world = nullptr);

  cv::Mat render(const ViewState& s);
  // The transform of the last render (or of the world / fixed bounds before any).
  const MapTransform& transform() const { return transform_; }
  bool hasTransform() const { return has_transform_; }

  // What a fitted view covers: plan waypoints and base stations, all poses and tracks, and
  // (with_laser) the current scan's points.
  static MetricBounds contentBounds(const ViewState& s, bool with_laser);

 private:
  void updateTransform(const ViewState& s);
  void drawLegend(cv::Mat& canvas, bool truth) const;

  MapOptions options_;
  std::shared_ptr<const sim::World> world_;
  MapTransform transform_;
  bool has_transform_ = false;
  cv::Mat background_;  // the world, drawn once
};

}  // namespace tether::viewer
