#include "session/session_report.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/lcm_convert.h"
#include "session/gnuplot.h"
#include "session/session_log.h"
#include "session/session_summary.h"
#include "sim/top_down_map.h"

namespace tether::session {

namespace fs = std::filesystem;

namespace {

void drawTrack(cv::Mat& img, const sim::MapTransform& t, const std::vector<common::Pose2>& track,
               const cv::Scalar& color, int thickness) {
  for (std::size_t i = 1; i < track.size(); ++i) {
    cv::line(img, t.point(track[i - 1].translation()), t.point(track[i].translation()), color,
             thickness, cv::LINE_AA);
  }
}

void writeTrajectoryMap(const SessionLog& log, const std::vector<explorer_robot::CaptureRecord>& captures,
                        const sim::World& world, const std::string& png) {
  const sim::MapTransform t = sim::mapTransformFor(world, 120.0, 30);
  cv::Mat img = sim::drawTopDownMap(world, t);
  std::vector<common::Pose2> truth, fused, odo;
  for (const auto& p : log.truth_explorer) truth.push_back(p.pose);
  for (const auto& p : log.explorer_poses) {
    fused.push_back(common::fromLcm(p.pose));
    odo.push_back(common::fromLcm(p.odometry_pose));
  }
  const cv::Scalar kTruth(0, 160, 0), kFused(200, 80, 0), kOdo(0, 0, 220);
  drawTrack(img, t, odo, kOdo, 2);
  drawTrack(img, t, truth, kTruth, 3);
  drawTrack(img, t, fused, kFused, 1);
  for (const auto& c : captures) {
    cv::circle(img, t.point(c.fused.translation()), 4, kFused, 1, cv::LINE_AA);
    cv::drawMarker(img, t.point(c.odometry.translation()), kOdo,
                   cv::MARKER_TILTED_CROSS, 7, 1, cv::LINE_AA);
  }
  if (!log.truth_base.empty()) sim::drawPose(img, t, log.truth_base.back().pose, 0.2, cv::Scalar(120, 0, 120));
  // Legend in a band under the map, so that it never hides a track.
  cv::Mat band(70, img.cols, img.type(), cv::Scalar(255, 255, 255));
  int y = 18;
  for (const auto& [label, color] : {std::pair<const char*, cv::Scalar>{"odometry only (x: captures)", kOdo},
                                     {"tracker-corrected (o: captures)", kFused},
                                     {"ground truth", kTruth}}) {
    cv::line(band, {10, y - 4}, {40, y - 4}, color, 2, cv::LINE_AA);
    cv::putText(band, label, {46, y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    y += 20;
  }
  cv::vconcat(img, band, img);
  cv::imwrite(png, img);
}

}  // namespace

std::string writeSessionReport(const std::string& session_dir, const sim::World& world,
                               const std::string& stop_reason) {
  const std::string log_path = (fs::path(session_dir) / "session.lcmlog").string();
  if (!fs::exists(log_path)) throw std::runtime_error("no session log at " + log_path);
  const SessionLog log = readSessionLog(log_path);
  const explorer_robot::CaptureStore store(session_dir);
  const SessionSummary s = summarize(log, store.records());

  nlohmann::json j = toJson(s);
  j["world"] = world.name;
  j["stopped_because"] = stop_reason;
  j["bad_log_events"] = log.bad_events;
  // Every process's last word: its state and counters (rejections, bad messages, ...).
  for (const auto& [process, st] : log.last_status) {
    nlohmann::json c;
    for (int i = 0; i < st.num_counters; ++i) c[st.counter_names[i]] = st.counter_values[i];
    j["processes"][process] = {{"state", st.state}, {"detail", st.detail}, {"counters", c}};
  }
  if (log.last_status.count("explorer")) {
    const auto& st = log.last_status.at("explorer");
    j["waypoints"] = {{"done", st.done}, {"total", st.total}};
  }
  std::ofstream(fs::path(session_dir) / "summary.json") << j.dump(2) << "\n";

  writeTrajectoryMap(log, store.records(), world, (fs::path(session_dir) / "trajectories.png").string());
  Chart chart;
  chart.title = "Explorer position error against distance travelled (" + world.name + ")";
  chart.xlabel = "distance travelled (m)";
  chart.ylabel = "position error against truth (cm)";
  Series odo{"odometry only", {}, "lines lw 2"}, fused{"tracker-corrected", {}, "lines lw 2"};
  for (const auto& [d, e] : s.odometry_error_by_distance) odo.points.push_back({d, 100 * e});
  for (const auto& [d, e] : s.fused_error_by_distance) fused.points.push_back({d, 100 * e});
  chart.series = {odo, fused};
  std::string err;
  if (s.odometry_error_by_distance.size() < 2) {
    std::fprintf(stderr, "session report: too few pose estimates for the error chart\n");
  } else if (!plotChart(chart, (fs::path(session_dir) / "odometry_error.png").string(), &err)) {
    std::fprintf(stderr, "session report: %s\n", err.c_str());
  }

  char line[256];
  std::snprintf(line, sizeof line,
                "%d captures over %.1f m; capture error fused %.2f cm mean / %.2f max, odometry "
                "%.1f cm mean / %.1f max",
                s.captures, s.distance_m, 100 * s.fused.mean, 100 * s.fused.max,
                100 * s.odometry.mean, 100 * s.odometry.max);
  return line;
}

}  // namespace tether::session
