// tether-explorer's single-robot mode over LCM: LocalizationWalk fed from EXPLORER_ODOM,
// EXPLORER_CAMERA and VISUAL_FIX; publishes EXPLORER_CMD, CAMERA_REQUEST, EXPLORER_POSE and
// STATUS, and writes one CSV line per stop.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "common/angle.h"
#include "common/channels.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/number_list.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "explorer_robot/explorer_processes.h"
#include "explorer_robot/localization_walk.h"
#include "explorer_robot/map_view_chooser.h"
#include "landmarks/map_area.h"
#include "landmarks/map_file.h"
#include "occupancy/map_server_file.h"
#include "planner/grid_floor.h"
#include "planner/random_poses.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace tether::explorer_robot {

namespace ch = tether::common::channels;
using tether::common::Pose2;

tether::velocity_cmd_t velocityMessage(int64_t utime, const common::VelocityCommand& c) {
  tether::velocity_cmd_t cmd;
  cmd.utime = utime;
  cmd.v = c.v;
  cmd.omega = c.omega;
  cmd.stop = c.v == 0.0 && c.omega == 0.0;
  return cmd;
}

tether::camera_request_t imageRequestMessage(int64_t utime, int64_t request_id) {
  tether::camera_request_t req{};
  req.utime = utime;
  req.request_id = request_id;
  req.camera = "explorer";
  req.action = tether::camera_request_t::CAPTURE;
  req.pan = 0.0;
  return req;
}

// Writes `text` with one write() on an O_APPEND descriptor and syncs it: a line is on disk
// whole, or not at all, if the process dies.
void appendDurably(const std::string& path, const std::string& text, bool truncate) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | (truncate ? O_TRUNC : O_APPEND), 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " for writing");
  const ssize_t n = ::write(fd, text.data(), text.size());
  ::fsync(fd);
  ::close(fd);
  if (n != static_cast<ssize_t>(text.size())) throw std::runtime_error("cannot write " + path);
}

namespace {

// --walk-area and --map usually name the same file: it is read once.
class MapCache {
 public:
  const tether::landmarks::LandmarkMap& get(const std::string& file) {
    if (!read_map_ || read_map_->first != file)
      read_map_.emplace(file, tether::landmarks::loadMap(file));
    return read_map_->second;
  }

 private:
  std::optional<std::pair<std::string, tether::landmarks::LandmarkMap>> read_map_;
};

// --start with --start-sigma (position, heading) as the walk's first belief.
tether::common::PoseWithCovariance startBelief(const SingleRobotOptions& o) {
  tether::common::PoseWithCovariance start;
  start.pose = o.start;
  const auto sig = tether::common::parseNumberList(o.start_sigma_text, 2, "--start-sigma");
  if (!(sig[0] > 0.0 && sig[1] > 0.0)) {
    throw std::invalid_argument("--start-sigma '" + o.start_sigma_text +
                                "': expected two positive values");
  }
  start.cov = Eigen::Vector3d(sig[0] * sig[0], sig[0] * sig[0], sig[1] * sig[1]).asDiagonal();
  return start;
}

// --view-headings in radians.
std::vector<double> viewHeadings(const SingleRobotOptions& o) {
  const std::size_t n_views = static_cast<std::size_t>(std::count(
                                  o.view_headings_text.begin(), o.view_headings_text.end(), ',')) +
                              1;
  std::vector<double> views;
  for (double deg :
       tether::common::parseNumberList(o.view_headings_text, n_views, "--view-headings"))
    views.push_back(tether::common::deg2rad(deg));
  return views;
}

// The route keeps to the free floor of the floor plan; the start must be on it.
tether::planner::FloorMap loadFloor(const SingleRobotOptions& o, const Pose2& start,
                                    double clearance) {
  tether::planner::FloorMap floor;
  floor.name = o.floor_plan;
  floor.grid = std::make_shared<tether::planner::GridFloor>(
      tether::occupancy::loadMapServerFile(o.floor_plan));
  if (!floor.isFree(start.translation(), clearance)) {
    throw std::invalid_argument("--start (" + std::to_string(start.x) + ", " +
                                std::to_string(start.y) + ") is not on the free floor of " +
                                o.floor_plan + " (clearance " + std::to_string(clearance) + " m)");
  }
  return floor;
}

// With --walk-area: `area` is where the map was learned and the rule keeps the stops in it.
// Without: no rule. The rule refers to `area`, which must outlive it.
tether::planner::StepAllowed walkAreaRule(const SingleRobotOptions& o, MapCache& maps,
                                          const Pose2& start,
                                          std::optional<tether::landmarks::MapArea>& area) {
  if (o.walk_area_file.empty()) return {};
  try {
    area.emplace(maps.get(o.walk_area_file));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--walk-area '" + o.walk_area_file + "': " + e.what());
  }
  std::cerr << "tether-explorer: stops kept where " << o.walk_area_file << " was learned ("
            << area->positions().size() << " training positions, within " << area->spacing()
            << " m of one)\n";
  if (!area->contains(start.translation())) {
    std::cerr << "tether-explorer: warning: the start is " << area->distance(start.translation())
              << " m from the map's training positions; walking towards them\n";
  }
  // From outside the area only steps towards it, so that a start elsewhere still gets there.
  return [&area](const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    return area->contains(to) ||
           (!area->contains(from) && area->distance(to) < area->distance(from));
  };
}

// The walk on the bus: fed from odometry, images and fixes; publishes commands, image
// requests, the pose and STATUS; one CSV line per stop.
class WalkProcess {
 public:
  WalkProcess(const SingleRobotOptions& o, LocalizationWalk& walk, std::string csv)
      : o_(o), walk_(walk), csv_(std::move(csv)), node_(o.lcm_url, o.prefix, o.auth_key) {}

  void subscribe() {
    node_.subscribe<tether::odometry_t>(
        ch::kExplorerOdom,
        [this](const tether::odometry_t& m, const std::string&) {
          if (m.utime <= latest_odom_utime_) return;
          latest_odom_utime_ = m.utime;
          now_ = std::max(now_, m.utime);
          if (!walk_.addOdometry(m.utime, tether::common::fromLcm(m.pose))) ++odometry_rejected_;
        },
        tether::common::validateMessage<tether::odometry_t>);
    node_.subscribe<tether::image_t>(
        ch::kExplorerCamera,
        [this](const tether::image_t& m, const std::string&) {
          walk_.imageArrived(m.request_id, m.utime);
        },
        tether::common::validateMessage<tether::image_t>);
    node_.subscribe<tether::visual_fix_t>(
        ch::kVisualFix,
        [this](const tether::visual_fix_t& m, const std::string&) {
          walk_.visualFix(m.utime,
                          {tether::common::fromLcm(m.pose), tether::common::covFromArray(m.cov)},
                          m.accepted);
        },
        tether::common::validateMessage<tether::visual_fix_t>);
  }

  // Steps the walk on each new message time until Ctrl-C.
  void run() {
    int64_t last_step = 0, last_pose_pub = 0, last_status_pub = 0;
    while (!tether::common::shutdownRequested()) {
      node_.handleAll(50);
      if (now_ == 0 || now_ == last_step) continue;  // act on new message time only
      last_step = now_;
      const int64_t now = now_;
      const WalkOutputs out = walk_.step(now);

      node_.publish(ch::kExplorerCmd, velocityMessage(now, out.cmd));

      if (out.request_image) {
        node_.publish(ch::kCameraRequest, imageRequestMessage(now, *out.request_image));
      }
      if (out.stop) {
        const WalkStopRecord& r = *out.stop;
        appendDurably(csv_, walkStopCsvLine(r) + "\n");
        std::cerr << "tether-explorer: stop " << r.step << "/" << walk_.stepCount() << ": fix "
                  << fixOutcomeName(r.outcome) << ", fused (" << r.fused.x << ", " << r.fused.y
                  << "), odometry (" << r.odometry.x << ", " << r.odometry.y << ")\n";
      }
      // Every stop's fused pose goes out at once, besides the 10 Hz stream.
      if (out.stop) publishPose(&*out.stop);
      if (walk_.ekf().initialized() && now - last_pose_pub >= 100000) {
        last_pose_pub = now;
        publishPose(nullptr);
      }
      if (out.stop || now - last_status_pub >= 500000 || walk_.done()) {
        last_status_pub = now;
        publishStatus(now);
      }
    }
  }

 private:
  // The current estimate, or (for a stop) the stop's record: its fused pose at its own time.
  void publishPose(const WalkStopRecord* stop) {
    const auto& ekf = walk_.ekf();
    tether::pose_estimate_t pe;
    pe.utime = stop ? stop->utime : ekf.utime();
    pe.pose = tether::common::toLcm(stop ? stop->fused : ekf.pose());
    tether::common::covToArray(stop ? stop->fused_cov : ekf.covariance(), pe.cov);
    pe.odometry_pose = tether::common::toLcm(stop ? stop->odometry : ekf.odometryOnly().pose);
    pe.sources = tether::pose_estimate_t::ODOMETRY |
                 (walk_.counters().fixes_used > 0 ? tether::pose_estimate_t::VISUAL : 0);
    const auto counts = ekf.counts();
    pe.updates_accepted = static_cast<int32_t>(counts.accepted);
    pe.updates_rejected = static_cast<int32_t>(counts.rejected);
    node_.publish(ch::kExplorerPose, pe);
  }

  void publishStatus(int64_t utime) {
    const WalkCounters& c = walk_.counters();
    std::map<std::string, int64_t> counters = {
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
        {"odometry_rejected", odometry_rejected_},
        {"bad_messages", node_.badMessageCount()}};
    counters.merge(tether::common::rejectCounters(node_));
    const std::string detail = "single-robot step=" + std::to_string(walk_.stepsDone()) + "/" +
                               std::to_string(walk_.stepCount()) +
                               " seed=" + std::to_string(o_.seed);
    node_.publish(ch::kStatus, tether::common::makeStatus(
                                   utime, "explorer", LocalizationWalk::stateName(walk_.state()),
                                   detail, walk_.stepsDone(), walk_.stepCount(), counters));
  }

  const SingleRobotOptions& o_;
  LocalizationWalk& walk_;
  const std::string csv_;
  tether::common::LcmNode node_;
  int64_t now_ = 0, latest_odom_utime_ = 0, odometry_rejected_ = 0;
};

}  // namespace

void runSingleRobot(const SingleRobotOptions& o) {
  const tether::common::PoseWithCovariance start = startBelief(o);
  const std::vector<double> views = viewHeadings(o);
  tether::planner::RandomWalkParams wp;
  const tether::planner::FloorMap floor = loadFloor(o, start.pose, wp.clearance);
  MapCache maps;
  std::optional<tether::landmarks::MapArea> area;
  const tether::planner::StepAllowed allowed = walkAreaRule(o, maps, start.pose, area);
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
    auto localizer =
        std::make_shared<const tether::localization::MapLocalizer>(maps.get(o.map_file));
    walk.setViewChooser(tether::explorer_robot::mapViewChooser(localizer));
    std::cerr << "tether-explorer: views chosen by the map " << o.map_file << " ("
              << localizer->map().landmarkCount() << " landmarks)\n";
  }

  std::filesystem::create_directories(o.out_dir);
  const std::string csv = (std::filesystem::path(o.out_dir) / "localization_walk.csv").string();
  appendDurably(csv, walkStopCsvHeader() + "\n", /*truncate=*/true);

  WalkProcess process(o, walk, csv);
  process.subscribe();
  std::cerr << "tether-explorer: single-robot walk of " << goals.size() << " steps (seed " << o.seed
            << ") from (" << start.pose.x << ", " << start.pose.y << ", " << start.pose.theta
            << "), " << views.size() << " view heading(s), stops written to " << csv << "\n";
  process.run();
}

}  // namespace tether::explorer_robot
