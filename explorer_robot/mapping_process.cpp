// tether-explorer's mapping mode over LCM: MappingNode fed from EXPLORER_ODOM, TRACKER,
// RELOCATION, FLOOR_MAP and EXPLORER_CAMERA; publishes EXPLORER_CMD, CAMERA_REQUEST, CAPTURE,
// RELOCATION, EXPLORER_POSE, PLAN and STATUS. Captures go to the session directory first.
#include <filesystem>
#include <iostream>

#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "common/target_geometry.h"
#include "explorer_robot/capture_store.h"
#include "explorer_robot/explorer_processes.h"
#include "explorer_robot/mapping_node.h"
#include "occupancy/map_server_file.h"
#include "tether/camera_request_t.hpp"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/relocation_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace tether::explorer_robot {

namespace ch = common::channels;

namespace {

MappingNodeParams nodeParams(const MappingOptions& o) {
  MappingNodeParams p;
  p.start = o.start;
  p.odometry_start = o.odometry_start;
  p.coverage.spacing = o.spacing;
  p.coverage.headings = o.headings;
  p.coverage.tracker_range = o.tracker_range;
  p.coverage.base_radius = o.base_radius;
  p.coverage.clearance = o.clearance;
  p.coverage.sight_margin = common::ThreePlaneTarget{}.fin_length;
  return p;
}

// A restarted explorer's floor as it last planned on (OUT/floor_map.yaml), when it has captures.
std::optional<common::OccupancyGrid> resumedFloor(const std::string& out_dir, size_t stored) {
  const std::filesystem::path file = std::filesystem::path(out_dir) / "floor_map.yaml";
  if (stored == 0 || !std::filesystem::exists(file)) return std::nullopt;
  try {
    return occupancy::loadMapServerFile(file.string());
  } catch (const std::exception& e) {
    std::cerr << "tether-explorer: not using " << file << " for the restart: " << e.what() << "\n";
    return std::nullopt;
  }
}

tether::plan_t planMessage(const MappingNode& node, int64_t now, double spacing) {
  tether::plan_t m;
  m.utime = now;
  m.world = "";
  m.spacing = spacing;
  for (const auto& s : node.stations()) m.base_stations.push_back(common::toLcm(s));
  m.num_legs = static_cast<int32_t>(m.base_stations.size());
  for (const auto& w : node.mission().waypoints()) {
    tether::waypoint_t wt;
    wt.id = w.id;
    wt.leg = w.leg;
    wt.x = w.x;
    wt.y = w.y;
    wt.headings = w.headings;
    wt.num_headings = static_cast<int32_t>(w.headings.size());
    m.waypoints.push_back(wt);
  }
  m.num_waypoints = static_cast<int32_t>(m.waypoints.size());
  m.waypoints_done = node.mission().waypointsDone();
  return m;
}

tether::capture_t captureMessage(const CaptureRecord& rec, const tether::image_t& image,
                                 const MappingNode& node) {
  tether::capture_t c;
  c.utime = rec.utime;
  c.capture_id = rec.capture_id;
  c.leg = rec.leg;
  c.waypoint_id = rec.waypoint_id;
  c.heading_id = rec.heading_id;
  c.image = image;
  c.fused_pose = common::toLcm(rec.fused);
  common::covToArray(rec.fused_cov, c.fused_cov);
  c.odometry_pose = common::toLcm(rec.odometry);
  c.tracker_valid = rec.tracker_valid;
  c.tracker_pose = common::toLcm(rec.tracker);
  common::covToArray(node.lastFix() ? node.lastFix()->cov : Eigen::Matrix3d::Zero(), c.tracker_cov);
  return c;
}

tether::pose_estimate_t poseMessage(const MappingNode& node, int64_t now) {
  tether::pose_estimate_t pe;
  pe.utime = now;
  pe.pose = common::toLcm(node.ekf().pose());
  common::covToArray(node.ekf().covariance(), pe.cov);
  pe.odometry_pose = common::toLcm(node.odometryPose().value_or(node.ekf().pose()));
  pe.sources = tether::pose_estimate_t::ODOMETRY | tether::pose_estimate_t::TRACKER;
  const auto counts = node.ekf().counts();
  pe.updates_accepted = static_cast<int32_t>(counts.accepted);
  pe.updates_rejected = static_cast<int32_t>(counts.rejected);
  return pe;
}

// The explorer's STATUS: the mission's state and progress, and every counter.
tether::status_t statusMessage(const MappingNode& mapping, const common::LcmNode& node,
                               size_t stored, std::map<std::string, int64_t> c, int64_t now) {
  const Mission& mission = mapping.mission();
  for (const auto& [k, v] : mapping.counters()) c[k] = v;
  c["lost_events"] = mission.lostEvents();
  c["capture_retries"] = mission.captureRetries();
  c["captures_without_fresh_fix"] = mission.unfixedCaptures();
  c["stops_without_fresh_fix"] = mission.unfixedStops();
  c["bad_messages"] = node.badMessageCount();
  c.merge(common::rejectCounters(node));
  c["captures_stored"] = static_cast<int64_t>(stored);
  const std::string detail = "leg=" + std::to_string(mission.currentLeg()) + " " +
                             mapping.phaseName() +
                             " captures_pending=" + std::to_string(mission.capturesPending());
  return common::makeStatus(now, "explorer", Mission::stateName(mission.state()), detail,
                            mission.waypointsDone(), mission.waypointCount(), c);
}

// The disk is full: the robot stands still, says so, and the process ends with the captures so
// far kept (the session resumes from them once there is room).
int stopForStorage(common::LcmNode& node, int64_t now, const std::string& why, size_t stored) {
  node.publish(common::channels::kExplorerCmd, velocityMessage(now, {}));
  node.publish(common::channels::kStatus,
               common::makeStatus(now, "explorer", "disk_full", why.substr(0, 1000), 0, 0,
                                  {{"captures_stored", static_cast<int64_t>(stored)}}));
  std::cerr << "tether-explorer: stopping, the disk is full: " << why << "\n"
            << "tether-explorer: " << stored
            << " captures are kept; free space, then run the same command again on the same "
               "directory (tether-session --resume DIR) to resume\n";
  return kExitStorageFull;
}

}  // namespace

int runMapping(const MappingOptions& o) {
  std::optional<common::OccupancyGrid> floor_plan;
  if (!o.floor_plan.empty()) floor_plan = occupancy::loadMapServerFile(o.floor_plan);
  CaptureStore store(o.out_dir, static_cast<uint64_t>(o.reserve_mb * 1e6));
  std::string storage_full;  // why the last capture could not be stored
  MappingNodeParams params = nodeParams(o);
  params.resume_floor = resumedFloor(o.out_dir, store.size());
  MappingNode mapping(params, store.records(), floor_plan);
  common::LcmNode node(o.lcm_url, o.prefix, o.auth_key);
  int64_t now = 0;
  std::map<std::string, int64_t> counters;
  std::optional<common::StationGrid> newest_grid;

  node.subscribe<tether::odometry_t>(
      ch::kExplorerOdom,
      [&](const tether::odometry_t& m, const std::string&) {
        if (mapping.onOdometry(m.utime, common::fromLcm(m.pose))) now = std::max(now, m.utime);
      },
      common::validateMessage<tether::odometry_t>);
  node.subscribe<tether::tracker_t>(
      ch::kTracker,
      [&](const tether::tracker_t& m, const std::string&) {
        ++counters["tracker_messages"];
        if (!m.valid) {
          ++counters["tracker_invalid"];
          return;
        }
        mapping.onTracker(m.utime,
                          {common::fromLcm(m.explorer_pose), common::covFromArray(m.explorer_cov)});
      },
      common::validateMessage<tether::tracker_t>);
  node.subscribe<tether::relocation_t>(
      ch::kRelocation,
      [&](const tether::relocation_t& m, const std::string&) {
        try {
          if (const auto a = common::baseAnnouncementFromLcm(m)) mapping.onBase(*a);
        } catch (const std::invalid_argument&) {
          ++counters["rejected_relocation"];
        }
      },
      common::validateMessage<tether::relocation_t>);
  node.subscribe<tether::occupancy_grid_t>(
      ch::kFloorMap,
      [&](const tether::occupancy_grid_t& m, const std::string&) {
        try {
          newest_grid = common::stationGridFromLcm(m);
          mapping.onFloorGrid(*newest_grid);
        } catch (const std::invalid_argument&) {
          ++counters["rejected_floor_map"];
        }
      },
      common::validateMessage<tether::occupancy_grid_t>);
  node.subscribe<tether::image_t>(
      ch::kExplorerCamera,
      [&](const tether::image_t& m, const std::string&) {
        if (!mapping.wantsImage(m.request_id)) return;
        cv::Mat img;
        try {
          img = common::decodeImage(m);
        } catch (const std::exception&) {
          ++counters["images_bad"];
          return;  // the mission asks again after its timeout
        }
        CaptureRecord rec;
        try {
          rec = store.append(mapping.captureRecord(m.utime), img);
        } catch (const StorageFull& e) {
          storage_full = e.what();
          return;
        }
        node.publish(ch::kCapture, captureMessage(rec, m, mapping));
        mapping.captureStored();
      },
      common::validateMessage<tether::image_t>);

  std::cerr << "tether-explorer: mapping at spacing " << o.spacing << " m, " << o.headings
            << " heading(s), floor from "
            << (floor_plan ? "the floor plan " + o.floor_plan : std::string("the base's laser"))
            << (store.size() ? ", resuming " + std::to_string(store.size()) + " captures" : "")
            << ", " << o.reserve_mb << " MB kept free on its disk\n";

  int64_t last_step = 0, last_pose_pub = 0, last_status_pub = 0, last_plan_pub = 0;
  while (!common::shutdownRequested()) {
    node.handleAll(50);
    if (!storage_full.empty()) return stopForStorage(node, now, storage_full, store.size());
    if (now == 0 || now == last_step) continue;  // act on new message time only
    last_step = now;
    const MappingOutputs out = mapping.step(now);
    node.publish(ch::kExplorerCmd, velocityMessage(now, out.cmd));
    if (out.image_request) {
      node.publish(ch::kCameraRequest, imageRequestMessage(now, *out.image_request));
    }
    if (out.request) node.publish(ch::kRelocation, common::toLcm(*out.request));
    // The plan on change, and every 10 s for late subscribers.
    if (out.plan_changed || now - last_plan_pub >= 10000000) {
      last_plan_pub = now;
      node.publish(ch::kPlan, planMessage(mapping, now, o.spacing));
      // The floor as last planned on, for the user (a floor plan of the site).
      if (out.plan_changed && newest_grid) {
        occupancy::saveMapServerFile(newest_grid->grid, o.out_dir, "floor_map");
      }
    }
    if (mapping.ekf().initialized() && now - last_pose_pub >= 100000) {
      last_pose_pub = now;
      node.publish(ch::kExplorerPose, poseMessage(mapping, now));
    }
    const Mission& mission = mapping.mission();
    if (now - last_status_pub >= 500000 || mission.done()) {
      last_status_pub = now;
      node.publish(ch::kStatus, statusMessage(mapping, node, store.size(), counters, now));
    }
  }
  return 0;
}

}  // namespace tether::explorer_robot
