#include "session/trajectory_figure.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "common/lcm_convert.h"

namespace tether::session {

namespace {

void drawTrack(cv::Mat& img, const sim::MapTransform& t, const std::vector<common::Pose2>& track,
               const cv::Scalar& color, int thickness) {
  for (std::size_t i = 1; i < track.size(); ++i) {
    cv::line(img, t.point(track[i - 1].translation()), t.point(track[i].translation()), color,
             thickness, cv::LINE_AA);
  }
}

}  // namespace

TrajectoryCanvas trajectoryCanvas(const sim::World& world, double px_per_m, int fit_width_px) {
  if (px_per_m <= 0.0) {
    const auto [lo, hi] = world.bounds();
    const double extent_m = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 0.1});
    px_per_m = std::clamp((fit_width_px - 60) / extent_m, 40.0, 400.0);
  }
  TrajectoryCanvas c;
  c.transform = sim::mapTransformFor(world, px_per_m, 30);
  c.image = sim::drawTopDownMap(world, c.transform);
  return c;
}

ExplorerTracks explorerTracks(const SessionLog& log) {
  ExplorerTracks tracks;
  for (const auto& p : log.truth_explorer) tracks.truth.push_back(p.pose);
  // A single-robot explorer also publishes each stop's pose at the stop's own time, which can
  // precede the last message of the regular stream.
  std::vector<const tether::pose_estimate_t*> poses;
  for (const auto& p : log.explorer_poses) poses.push_back(&p);
  std::stable_sort(poses.begin(), poses.end(),
                   [](const auto* a, const auto* b) { return a->utime < b->utime; });
  for (const auto* p : poses) {
    tracks.fused.push_back(common::fromLcm(p->pose));
    tracks.odometry.push_back(common::fromLcm(p->odometry_pose));
  }
  return tracks;
}

void drawExplorerTracks(TrajectoryCanvas& c, const SessionLog& log) {
  const ExplorerTracks tracks = explorerTracks(log);
  drawTrack(c.image, c.transform, tracks.odometry, kOdometryColor, 2);
  drawTrack(c.image, c.transform, tracks.truth, kTruthColor, 3);
  drawTrack(c.image, c.transform, tracks.fused, kFusedColor, 1);
  if (!log.truth_base.empty())
    sim::drawPose(c.image, c.transform, log.truth_base.back().pose, 0.2, kBaseColor);
}

void appendLegend(cv::Mat& img, const std::vector<LegendEntry>& entries) {
  const int row = 20;
  cv::Mat band(10 + row * static_cast<int>(entries.size()), img.cols, img.type(),
               cv::Scalar(255, 255, 255));
  int y = 18;
  for (const LegendEntry& e : entries) {
    if (e.marker < 0) {
      cv::line(band, {10, y - 4}, {40, y - 4}, e.color, 2, cv::LINE_AA);
    } else {
      cv::drawMarker(band, {25, y - 4}, e.color, e.marker, 9, 2, cv::LINE_AA);
    }
    cv::putText(band, e.label, {46, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    y += row;
  }
  cv::vconcat(img, band, img);
}

}  // namespace tether::session
