// tether-explorer: the exploring robot.
// Mapping mode (default): follows the seed-spreader plan on its fused pose (EKF: odometry
// prediction, tracker updates), stops at each waypoint for a fresh tracker fix, turns to each
// capture heading, asks the camera for an image and records it (CAPTURE on LCM and the session
// directory). Publishes EXPLORER_POSE, PLAN and STATUS. Restarted on the same session directory
// it resumes the plan without duplicating or skipping captures.
// Single-robot mode (--single-robot): no base, no tracker. Drives a seeded random walk on its
// EKF (odometry prediction) and fuses the VISUAL_FIX of an image taken at each step's end
// (explorer_robot/localization_walk.h). Publishes EXPLORER_POSE and STATUS, and writes one CSV
// line per stop.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "common/angle.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/number_list.h"
#include "common/shutdown_signal.h"
#include "explorer_robot/capture_store.h"
#include "explorer_robot/localization_walk.h"
#include "explorer_robot/map_view_chooser.h"
#include "explorer_robot/mission.h"
#include "explorer_robot/plan_from_world.h"
#include "fusion/pose_ekf.h"
#include "landmarks/map_area.h"
#include "landmarks/map_file.h"
#include "planner/random_poses.h"
#include "planner/world_floor_map.h"
#include "sim/world.h"
#include "tether/camera_request_t.hpp"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace ch = tether::common::channels;
using tether::common::Pose2;
using namespace tether::explorer_robot;

namespace {

tether::status_t makeStatus(int64_t utime, const std::string& state, const std::string& detail,
                            int done, int total, const std::map<std::string, int64_t>& counters) {
  tether::status_t s;
  s.utime = utime;
  s.process = "explorer";
  s.state = state;
  s.detail = detail;
  s.done = done;
  s.total = total;
  for (const auto& [k, v] : counters) {
    s.counter_names.push_back(k);
    s.counter_values.push_back(v);
  }
  s.num_counters = static_cast<int32_t>(s.counter_names.size());
  return s;
}

void publishCommand(tether::common::LcmNode& node, int64_t now,
                    const tether::common::VelocityCommand& c) {
  tether::velocity_cmd_t cmd;
  cmd.utime = now;
  cmd.v = c.v;
  cmd.omega = c.omega;
  cmd.stop = c.v == 0.0 && c.omega == 0.0;
  node.publish(ch::kExplorerCmd, cmd);
}

void requestImage(tether::common::LcmNode& node, int64_t now, int64_t request_id) {
  tether::camera_request_t req;
  req.utime = now;
  req.request_id = request_id;
  req.camera = "explorer";
  req.action = tether::camera_request_t::CAPTURE;
  req.pan = 0.0;
  node.publish(ch::kCameraRequest, req);
}

void runMapping(const std::string& world_name, double spacing, int headings,
                const std::string& out_dir, const std::string& lcm_url, const std::string& prefix) {
  const tether::sim::World world = tether::sim::loadWorld(world_name);
  const PlannedMission planned = planMission(world, spacing, headings);
  CaptureStore store(out_dir);
  Mission mission(planned.waypoints);
  for (const auto& r : store.records()) mission.markDone(r.waypoint_id, r.heading_id);
  const bool resuming = store.size() > 0;

  tether::common::LcmNode node(lcm_url, prefix);
  tether::fusion::PoseEkf ekf;
  std::map<std::string, int64_t> counters;
  std::optional<Pose2> first_odom;
  std::optional<int64_t> last_fix_utime;
  std::optional<Pose2> last_fixed_pose;
  std::optional<tether::tracker_t> last_tracker;
  int base_station = -1;
  bool base_tracking = false;
  int64_t now = 0, last_pose_pub = 0, last_status_pub = 0;
  // Requests of the capture in progress are [first_request, next_request): a late answer to an
  // earlier request of the same capture is as good as the latest.
  int64_t first_request = -1, next_request = 1;
  MissionOutputs pending_capture;
  std::optional<Pose2> latest_odom;
  int64_t latest_odom_utime = 0;

  // The odometry-only estimate of the report starts at the known start pose; the filter starts
  // from the first tracker fix (so that a restarted explorer picks up wherever it stands).
  const Pose2 start = world.explorer_start;

  node.subscribe<tether::odometry_t>(
      ch::kExplorerOdom,
      [&](const tether::odometry_t& m, const std::string&) {
        const Pose2 odo = tether::common::fromLcm(m.pose);
        if (m.utime <= latest_odom_utime) return;
        now = std::max(now, m.utime);
        latest_odom = odo;
        latest_odom_utime = m.utime;
        if (!first_odom) first_odom = odo;
        if (ekf.initialized() && !ekf.addOdometry(m.utime, odo)) ++counters["odometry_rejected"];
      },
      tether::common::validateMessage<tether::odometry_t>);

  node.subscribe<tether::tracker_t>(
      ch::kTracker,
      [&](const tether::tracker_t& m, const std::string&) {
        ++counters["tracker_messages"];
        if (!m.valid) {
          ++counters["tracker_invalid"];
          return;
        }
        const tether::common::PoseWithCovariance z{tether::common::fromLcm(m.explorer_pose),
                                                   tether::common::covFromArray(m.explorer_cov)};
        if (!ekf.initialized()) {
          if (!latest_odom) return;  // need an odometry reference first
          ekf.initialize(m.utime, z.pose, z.cov, *latest_odom);
        } else {
          const auto r = ekf.updatePose(m.utime, z);
          if (!r.accepted()) {
            ++counters[r.status == tether::fusion::UpdateResult::Status::kRejected ? "fixes_gated"
                                                                                  : "fixes_unused"];
            return;
          }
        }
        last_fix_utime = m.utime;
        last_fixed_pose = ekf.pose();
        last_tracker = m;
      },
      tether::common::validateMessage<tether::tracker_t>);

  node.subscribe<tether::status_t>(ch::kStatus, [&](const tether::status_t& m, const std::string&) {
    if (m.process != "base") return;
    base_tracking = m.state == "tracking";
    const auto pos = m.detail.find("station=");
    if (pos != std::string::npos) base_station = std::atoi(m.detail.c_str() + pos + 8);
  });

  node.subscribe<tether::image_t>(
      ch::kExplorerCamera,
      [&](const tether::image_t& m, const std::string&) {
        if (first_request < 0 || m.request_id < first_request || m.request_id >= next_request) return;
        cv::Mat img;
        try {
          img = tether::common::decodeImage(m);
        } catch (const std::exception& e) {
          ++counters["images_bad"];
          return;  // the mission asks again after its timeout
        }
        CaptureRecord rec;
        rec.utime = m.utime;
        rec.leg = pending_capture.leg;
        rec.waypoint_id = pending_capture.waypoint_id;
        rec.heading_id = pending_capture.heading_id;
        rec.fused = ekf.pose();
        rec.fused_cov = ekf.covariance();
        rec.odometry = start.compose(first_odom->between(*latest_odom));
        rec.tracker_valid = last_tracker.has_value();
        if (last_tracker) rec.tracker = tether::common::fromLcm(last_tracker->explorer_pose);
        rec = store.append(rec, img);

        tether::capture_t c;
        c.utime = m.utime;
        c.capture_id = rec.capture_id;
        c.leg = rec.leg;
        c.waypoint_id = rec.waypoint_id;
        c.heading_id = rec.heading_id;
        c.image = m;
        c.fused_pose = tether::common::toLcm(rec.fused);
        tether::common::covToArray(rec.fused_cov, c.fused_cov);
        c.odometry_pose = tether::common::toLcm(rec.odometry);
        c.tracker_valid = rec.tracker_valid;
        c.tracker_pose = tether::common::toLcm(rec.tracker);
        if (last_tracker) std::copy(last_tracker->explorer_cov, last_tracker->explorer_cov + 9, c.tracker_cov);
        node.publish(ch::kCapture, c);
        ++counters["captures"];
        first_request = -1;
        mission.captureStored();
      },
      tether::common::validateMessage<tether::image_t>);

  tether::plan_t plan_msg = toPlanMessage(planned, world.name, spacing);
  std::cerr << "tether-explorer: " << planned.waypoints.size() << " waypoints in "
            << planned.stations.size() << " leg(s), " << mission.capturesPending()
            << " captures to take" << (resuming ? " (resuming)" : "") << "\n";

  int64_t last_step = 0;
  while (!tether::common::shutdownRequested()) {
    node.handleAll(50);
    if (now == 0 || now == last_step) continue;  // act on new message time only
    last_step = now;

    MissionInputs in;
    in.utime = now;
    in.pose = ekf.initialized() ? ekf.pose() : start;
    in.last_fix_utime = last_fix_utime;
    in.last_fixed_pose = last_fixed_pose;
    in.base_station = base_station;
    in.base_tracking = base_tracking;
    const MissionOutputs out = mission.step(in);

    publishCommand(node, now, out.cmd);

    if (out.request_capture) {
      if (first_request < 0) first_request = next_request;
      pending_capture = out;
      requestImage(node, now, next_request++);
    }

    if (ekf.initialized() && now - last_pose_pub >= 100000) {
      last_pose_pub = now;
      tether::pose_estimate_t pe;
      pe.utime = now;
      pe.pose = tether::common::toLcm(ekf.pose());
      tether::common::covToArray(ekf.covariance(), pe.cov);
      pe.odometry_pose = tether::common::toLcm(start.compose(first_odom->between(*latest_odom)));
      pe.sources = tether::pose_estimate_t::ODOMETRY | tether::pose_estimate_t::TRACKER;
      const auto counts = ekf.counts();
      pe.updates_accepted = static_cast<int32_t>(counts.accepted);
      pe.updates_rejected = static_cast<int32_t>(counts.rejected);
      node.publish(ch::kExplorerPose, pe);
    }
    if (now - last_status_pub >= 500000 || mission.done()) {
      last_status_pub = now;
      plan_msg.utime = now;
      plan_msg.waypoints_done = mission.waypointsDone();
      node.publish(ch::kPlan, plan_msg);
      counters["bad_messages"] = node.badMessageCount();
      counters["lost_events"] = mission.lostEvents();
      counters["capture_retries"] = mission.captureRetries();
      counters["captures_without_fresh_fix"] = mission.unfixedCaptures();
      counters["stops_without_fresh_fix"] = mission.unfixedStops();
      std::string detail = "leg=" + std::to_string(std::max(0, mission.currentLeg()));
      if (out.wants_base_at) detail = "leg=" + std::to_string(*out.wants_base_at);
      node.publish(ch::kStatus, makeStatus(now, Mission::stateName(mission.state()), detail,
                                           mission.waypointsDone(), mission.waypointCount(),
                                           counters));
    }
  }
}

// Writes `text` with one write() on an O_APPEND descriptor and syncs it: a line is on disk
// whole, or not at all, if the process dies.
void appendDurably(const std::string& path, const std::string& text, bool truncate = false) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | (truncate ? O_TRUNC : O_APPEND), 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " for writing");
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::fsync(fd);
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size())) throw std::runtime_error("cannot write " + path);
}

struct SingleRobotOptions {
  std::string world_name, out_dir, lcm_url, prefix;
  int walk_steps = 7;
  uint32_t seed = 1;
  std::string start_text, start_sigma_text = "0.01,0.0087", view_headings_text = "0,90,180,270";
  std::string map_file;  // empty: turn to the view heading nearest the step's direction
  std::string walk_area_file;  // a map: stops only where it was learned; empty: anywhere free
  double fix_timeout_s = 10.0;
  int max_views = 4;  // look again after a rejected view (explorer_robot/README.md: measured)
};

void runSingleRobot(const SingleRobotOptions& o) {
  const tether::sim::World world = tether::sim::loadWorld(o.world_name);
  tether::common::PoseWithCovariance start;
  start.pose = world.explorer_start;
  if (!o.start_text.empty()) {
    const auto v = tether::common::parseNumberList(o.start_text, 3, "--start");
    start.pose = Pose2(v[0], v[1], v[2]);
  }
  const auto sig = tether::common::parseNumberList(o.start_sigma_text, 2, "--start-sigma");
  if (!(sig[0] > 0.0 && sig[1] > 0.0)) {
    throw std::invalid_argument("--start-sigma '" + o.start_sigma_text +
                                "': expected two positive values");
  }
  start.cov = Eigen::Vector3d(sig[0] * sig[0], sig[0] * sig[0], sig[1] * sig[1]).asDiagonal();
  const std::size_t n_views =
      static_cast<std::size_t>(std::count(o.view_headings_text.begin(), o.view_headings_text.end(), ',')) + 1;
  std::vector<double> views;
  for (double deg : tether::common::parseNumberList(o.view_headings_text, n_views, "--view-headings"))
    views.push_back(tether::common::deg2rad(deg));

  // The route: the simulator's base stands at its start even when unused, so keep clear of it.
  tether::planner::FloorMap floor = tether::planner::floorMapFromWorld(world);
  floor.keep_out = {{world.base_start.translation(), world.base.radius}};
  tether::planner::RandomWalkParams wp;
  if (!floor.isFree(start.pose.translation(), wp.clearance)) {
    throw std::invalid_argument("start (" + std::to_string(start.pose.x) + ", " +
                                std::to_string(start.pose.y) + ") is not in the free space of '" +
                                world.name + "' (clearance " + std::to_string(wp.clearance) + " m)");
  }
  // --walk-area and --map usually name the same file: it is read once.
  std::optional<std::pair<std::string, tether::landmarks::LandmarkMap>> read_map;
  auto readMap = [&read_map](const std::string& file) -> const tether::landmarks::LandmarkMap& {
    if (!read_map || read_map->first != file)
      read_map.emplace(file, tether::landmarks::loadMap(file));
    return read_map->second;
  };
  tether::planner::StepAllowed allowed;
  std::optional<tether::landmarks::MapArea> area;
  if (!o.walk_area_file.empty()) {
    try {
      area.emplace(readMap(o.walk_area_file));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--walk-area '" + o.walk_area_file + "': " + e.what());
    }
    // From outside the area only steps towards it, so that a start elsewhere still gets there.
    allowed = [&area](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
      return area->contains(to) || (!area->contains(from) && area->distance(to) < area->distance(from));
    };
    std::cerr << "tether-explorer: stops kept where " << o.walk_area_file << " was learned ("
              << area->positions().size() << " training positions, within "
              << area->spacing() << " m of one)\n";
    if (!area->contains(start.pose.translation())) {
      std::cerr << "tether-explorer: warning: the start is " << area->distance(start.pose.translation())
                << " m from the map's training positions; walking towards them\n";
    }
  }
  const std::vector<Pose2> goals =
      tether::planner::randomWalk(floor, start.pose, o.walk_steps, wp, o.seed, allowed);

  LocalizationWalkParams params;
  params.fix_timeout_s = o.fix_timeout_s;
  params.max_views = o.max_views;
  // A fix is applied at its image's time: the odometry buffer must reach back that far.
  params.ekf.buffer_horizon_s = std::max(params.ekf.buffer_horizon_s, 2.0 * o.fix_timeout_s);
  LocalizationWalk walk(goals, views, start, params);
  if (!o.map_file.empty()) {
    // The map guides where to look: the direction with the most landmarks from the estimate.
    auto localizer = std::make_shared<const tether::landmarks::MapLocalizer>(readMap(o.map_file));
    walk.setViewChooser(tether::explorer_robot::mapViewChooser(localizer));
    std::cerr << "tether-explorer: views chosen by the map " << o.map_file << " ("
              << localizer->map().landmarkCount() << " landmarks)\n";
  }

  std::filesystem::create_directories(o.out_dir);
  const std::string csv = (std::filesystem::path(o.out_dir) / "localization_walk.csv").string();
  appendDurably(csv, walkStopCsvHeader() + "\n", /*truncate=*/true);

  tether::common::LcmNode node(o.lcm_url, o.prefix);
  int64_t now = 0, latest_odom_utime = 0, odometry_rejected = 0;
  node.subscribe<tether::odometry_t>(
      ch::kExplorerOdom,
      [&](const tether::odometry_t& m, const std::string&) {
        if (m.utime <= latest_odom_utime) return;
        latest_odom_utime = m.utime;
        now = std::max(now, m.utime);
        if (!walk.addOdometry(m.utime, tether::common::fromLcm(m.pose))) ++odometry_rejected;
      },
      tether::common::validateMessage<tether::odometry_t>);
  node.subscribe<tether::image_t>(
      ch::kExplorerCamera,
      [&](const tether::image_t& m, const std::string&) { walk.imageArrived(m.request_id, m.utime); },
      tether::common::validateMessage<tether::image_t>);
  node.subscribe<tether::visual_fix_t>(
      ch::kVisualFix,
      [&](const tether::visual_fix_t& m, const std::string&) {
        walk.visualFix(m.utime, {tether::common::fromLcm(m.pose), tether::common::covFromArray(m.cov)},
                       m.accepted);
      },
      tether::common::validateMessage<tether::visual_fix_t>);

  std::cerr << "tether-explorer: single-robot walk of " << goals.size() << " steps (seed " << o.seed
            << ") from (" << start.pose.x << ", " << start.pose.y << ", " << start.pose.theta
            << "), " << views.size() << " view heading(s), stops written to " << csv << "\n";

  // The current estimate, or (for a stop) the stop's record: its fused pose at its own time.
  auto publishPose = [&](const WalkStopRecord* stop) {
    const auto& ekf = walk.ekf();
    tether::pose_estimate_t pe;
    pe.utime = stop ? stop->utime : ekf.utime();
    pe.pose = tether::common::toLcm(stop ? stop->fused : ekf.pose());
    tether::common::covToArray(stop ? stop->fused_cov : ekf.covariance(), pe.cov);
    pe.odometry_pose = tether::common::toLcm(stop ? stop->odometry : ekf.odometryOnly().pose);
    pe.sources = tether::pose_estimate_t::ODOMETRY |
                 (walk.counters().fixes_used > 0 ? tether::pose_estimate_t::VISUAL : 0);
    const auto counts = ekf.counts();
    pe.updates_accepted = static_cast<int32_t>(counts.accepted);
    pe.updates_rejected = static_cast<int32_t>(counts.rejected);
    node.publish(ch::kExplorerPose, pe);
  };
  auto publishStatus = [&](int64_t utime) {
    const WalkCounters& c = walk.counters();
    const std::map<std::string, int64_t> counters = {
        {"fixes_used", c.fixes_used},
        {"fixes_gated", c.fixes_gated},
        {"fixes_rejected_by_localizer", c.fixes_rejected_by_localizer},
        {"extra_views", c.extra_views},
        {"fixes_timed_out", c.fixes_timed_out},
        {"fixes_invalid", c.fixes_invalid},
        {"fixes_unmatched", c.fixes_unmatched},
        {"stops_without_image", c.stops_without_image},
        {"image_retries", c.image_retries},
        {"images_unmatched", c.images_unmatched},
        {"steps_blocked", c.steps_blocked},
        {"odometry_rejected", odometry_rejected},
        {"bad_messages", node.badMessageCount()}};
    const std::string detail = "single-robot step=" + std::to_string(walk.stepsDone()) + "/" +
                               std::to_string(walk.stepCount()) + " seed=" + std::to_string(o.seed);
    node.publish(ch::kStatus, makeStatus(utime, LocalizationWalk::stateName(walk.state()), detail,
                                         walk.stepsDone(), walk.stepCount(), counters));
  };

  int64_t last_step = 0, last_pose_pub = 0, last_status_pub = 0;
  while (!tether::common::shutdownRequested()) {
    node.handleAll(50);
    if (now == 0 || now == last_step) continue;  // act on new message time only
    last_step = now;
    const WalkOutputs out = walk.step(now);

    publishCommand(node, now, out.cmd);

    if (out.request_image) {
      requestImage(node, now, *out.request_image);
    }
    if (out.stop) {
      const WalkStopRecord& r = *out.stop;
      appendDurably(csv, walkStopCsvLine(r) + "\n");
      std::cerr << "tether-explorer: stop " << r.step << "/" << walk.stepCount() << ": fix "
                << fixOutcomeName(r.outcome) << ", fused (" << r.fused.x << ", " << r.fused.y
                << "), odometry (" << r.odometry.x << ", " << r.odometry.y << ")\n";
    }
    // Every stop's fused pose goes out at once, besides the 10 Hz stream.
    if (out.stop) publishPose(&*out.stop);
    if (walk.ekf().initialized() && now - last_pose_pub >= 100000) {
      last_pose_pub = now;
      publishPose(nullptr);
    }
    if (out.stop || now - last_status_pub >= 500000 || walk.done()) {
      last_status_pub = now;
      publishStatus(now);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-explorer: the exploring robot.\n"
      "Mapping mode (default): the explorer of a two-robot mapping session. It follows the "
      "seed-spreader plan of --world at --spacing on its EKF (odometry + the base's TRACKER "
      "fixes) and records a CAPTURE at each waypoint and capture heading into --out/captures.\n"
      "Single-robot mode (--single-robot): no base, no tracker. The EKF starts at the world's "
      "explorer start (or --start) with the covariance of --start-sigma; the robot drives a "
      "random walk of --walk-steps steps (--seed) on its estimate (with --walk-area MAP, every "
      "step ends where MAP was learned). At each step's end it turns "
      "to the nearest of --view-headings (with --map: the one the map sees most from there), "
      "stops, asks for an image (CAMERA_REQUEST) and waits up to --fix-timeout s of message "
      "time for the VISUAL_FIX of that image (from tether-localize --lcm); an accepted fix that "
      "passes the EKF's Mahalanobis gate is fused with the odometry; a view the localizer "
      "rejects makes the robot turn to another of the view headings and look again (up to "
      "--max-views views at one stop). Publishes EXPLORER_POSE (with the odometry-only pose) "
      "and STATUS (state \"done\" at the end), and writes one line per stop to "
      "--out/localization_walk.csv."};
  std::string world_name = "tiny", out_dir, lcm_url, prefix;
  double spacing = 0.4;
  int headings = 1;
  bool single_robot = false;
  SingleRobotOptions so;
  app.add_option("--world", world_name, "World (for the plan and the start pose)")->capture_default_str();
  auto* o_spacing = app.add_option("--spacing", spacing, "Mapping: seed-spreader spacing, m")
                        ->check(CLI::Range(0.05, 5.0))->capture_default_str();
  auto* o_headings = app.add_option("--headings", headings, "Mapping: capture headings per waypoint: 1 or 4")
                         ->check(CLI::IsMember({1, 4}))->capture_default_str();
  app.add_option("--out", out_dir,
                 "Mapping: session directory (captures in OUT/captures). Single-robot: directory "
                 "of localization_walk.csv (replaced)")->required();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--prefix", prefix, "Channel name prefix");
  auto* f_single = app.add_flag("--single-robot", single_robot,
                                "Single-robot localization walk (see above) instead of mapping");
  const std::vector<CLI::Option*> single_only = {
      app.add_option("--walk-steps", so.walk_steps, "Single-robot: random-walk steps")
          ->check(CLI::Range(1, 10000))->capture_default_str(),
      app.add_option("--seed", so.seed, "Single-robot: seed of the random walk")->capture_default_str(),
      app.add_option("--start", so.start_text,
                     "Single-robot: start pose x,y,theta (m, m, rad; default: the world's)"),
      app.add_option("--start-sigma", so.start_sigma_text,
                     "Single-robot: start standard deviations s_xy,s_theta (m, rad)")
          ->capture_default_str(),
      app.add_option("--view-headings", so.view_headings_text,
                     "Single-robot: viewing directions the map knows, degrees, comma-separated")
          ->capture_default_str(),
      app.add_option("--map", so.map_file,
                     "Single-robot: the learned map; at each stop the robot then turns to the "
                     "view heading in which the map has the most landmarks from its estimate "
                     "(ties: the nearest to the step's direction)")
          ->check(CLI::ExistingFile),
      app.add_option("--walk-area", so.walk_area_file,
                     "Single-robot: a learned map; every step of the walk ends within one "
                     "training spacing of a position whose images gave its landmarks (default: "
                     "anywhere in the free space)")
          ->check(CLI::ExistingFile),
      app.add_option("--max-views", so.max_views,
                     "Single-robot: viewing directions tried at one stop while the localizer "
                     "rejects the view (1: one view per stop, as the paper's walk)")
          ->check(CLI::Range(1, 16))->capture_default_str(),
      app.add_option("--fix-timeout", so.fix_timeout_s,
                     "Single-robot: s of message time to wait for an image's VISUAL_FIX")
          ->check(CLI::Range(0.1, 600.0))->capture_default_str()};
  for (CLI::Option* opt : single_only) opt->needs(f_single);
  f_single->excludes(o_spacing)->excludes(o_headings);
  CLI11_PARSE(app, argc, argv);

  tether::common::installShutdownHandlers();
  try {
    if (single_robot) {
      so.world_name = world_name;
      so.out_dir = out_dir;
      so.lcm_url = lcm_url;
      so.prefix = prefix;
      runSingleRobot(so);
    } else {
      runMapping(world_name, spacing, headings, out_dir, lcm_url, prefix);
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-explorer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
