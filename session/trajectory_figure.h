#pragma once
// The pieces of a session's top-down trajectory figure (OpenCV, over the world's map from
// sim/top_down_map.h), shared by the mapping and the localization reports: the canvas, the
// explorer's true, fused and odometry-only tracks from the log, lines and a legend band under
// the map (so that it never hides a track).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "session/session_log.h"
#include "sim/top_down_map.h"
#include "sim/world.h"

namespace tether::session {

// One colour per estimate in every session figure (BGR).
inline const cv::Scalar kTruthColor(0, 160, 0);
inline const cv::Scalar kFusedColor(200, 80, 0);
inline const cv::Scalar kOdometryColor(0, 0, 220);
inline const cv::Scalar kBaseColor(120, 0, 120);

struct TrajectoryCanvas {
  sim::MapTransform transform;
  cv::Mat image;
};
// The world's map at px_per_m (the mapping report's 120), or, with px_per_m <= 0, at the scale
// that makes its larger side about `fit_width_px` long (errors of a few cm need a large scale).
TrajectoryCanvas trajectoryCanvas(const sim::World& world, double px_per_m = 120.0,
                                  int fit_width_px = 900);

struct ExplorerTracks {
  std::vector<common::Pose2> truth, fused, odometry;  // in time order
};
// The explorer's TRUTH and its EXPLORER_POSE messages (fused pose, odometry-only pose).
ExplorerTracks explorerTracks(const SessionLog& log);

// Draws the three tracks (odometry below, truth, fused on top) and the base where it ended.
void drawExplorerTracks(TrajectoryCanvas& canvas, const SessionLog& log);

struct LegendEntry {
  std::string label;
  cv::Scalar color;
  int marker = -1;  // a cv::MarkerTypes symbol, or -1 for a line
};
// Appends a white band with one legend row per entry under the image.
void appendLegend(cv::Mat& image, const std::vector<LegendEntry>& entries);

}  // namespace tether::session
