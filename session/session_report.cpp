#include "session/session_report.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "session/gnuplot.h"
#include "session/session_log.h"
#include "session/session_summary.h"
#include "session/trajectory_figure.h"

namespace tether::session {

namespace fs = std::filesystem;

namespace {

void writeTrajectoryMap(const SessionLog& log,
                        const std::vector<explorer_robot::CaptureRecord>& captures,
                        const sim::World& world, const std::string& png) {
  TrajectoryCanvas c = trajectoryCanvas(world);
  drawExplorerTracks(c, log);
  for (const auto& r : captures) {
    cv::circle(c.image, c.transform.point(r.fused.translation()), 4, kFusedColor, 1, cv::LINE_AA);
    cv::drawMarker(c.image, c.transform.point(r.odometry.translation()), kOdometryColor,
                   cv::MARKER_TILTED_CROSS, 7, 1, cv::LINE_AA);
  }
  appendLegend(c.image, {{"odometry only (x: captures)", kOdometryColor},
                         {"tracker-corrected (o: captures)", kFusedColor},
                         {"ground truth", kTruthColor}});
  cv::imwrite(png, c.image);
}

}  // namespace

std::string writeSessionReport(const std::string& session_dir, const sim::World& world,
                               const std::string& stop_reason,
                               const std::optional<LiveProgress>& live,
                               const nlohmann::json& extra) {
  const std::string log_path = (fs::path(session_dir) / "session.lcmlog").string();
  if (!fs::exists(log_path)) throw std::runtime_error("no session log at " + log_path);
  const SessionLog log = readSessionLog(log_path);
  const explorer_robot::CaptureStore store(session_dir);
  const SessionSummary s = summarize(log, store.records());

  nlohmann::json j = toJson(s);
  j["world"] = world.name;
  // The file too: a world given by path is found again by the tools reading this summary.
  if (fs::exists(world.source)) j["world_file"] = fs::absolute(world.source).string();
  j["profile"] = sensorProfileOf(log);
  j["stopped_because"] = stop_reason;
  j["bad_log_events"] = log.bad_events;
  // Every process's last word: its state and counters (rejections, bad messages, ...).
  j["processes"] = processesJson(log);
  std::optional<LiveProgress> logged;
  if (log.last_status.count("explorer")) {
    const auto& st = log.last_status.at("explorer");
    logged = LiveProgress{st.done, st.total};
  }
  if (live) {
    j["waypoints"] = {{"done", live->done}, {"total", live->total}};
    // The recorded log missed the explorer's last word (a datagram dropped on a loaded host):
    // say so rather than report the stale one.
    if (!logged || logged->done != live->done) {
      j["waypoints"]["logged_done"] = logged ? nlohmann::json(logged->done) : nlohmann::json();
      j["warnings"].push_back("the session log misses the explorer's last STATUS (waypoints done " +
                              std::to_string(live->done) + " as received live, " +
                              (logged ? std::to_string(logged->done) : std::string("none")) +
                              " in the log)");
    }
  } else if (logged) {
    j["waypoints"] = {{"done", logged->done}, {"total", logged->total}};
  }
  j["rejected"] = rejectedJson(log, extra.value("launcher_rejected", nlohmann::json::object()));
  j.update(extra);
  std::ofstream(fs::path(session_dir) / "summary.json") << j.dump(2) << "\n";

  writeTrajectoryMap(log, store.records(), world,
                     (fs::path(session_dir) / "trajectories.png").string());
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
  const int64_t rejected = j["rejected"]["total"];
  if (rejected > 0)
    return std::string(line) + "; " + std::to_string(rejected) + " bad messages rejected";
  return line;
}

}  // namespace tether::session
