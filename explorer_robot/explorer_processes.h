#pragma once
// The two modes of tether-explorer as LCM processes: thin wrappers that feed the mode's logic
// (MappingNode, LocalizationWalk) from the bus and publish what it asks for.

#include <cstdint>
#include <optional>
#include <string>

#include "common/pose2.h"
#include "common/waypoint_controller.h"
#include "tether/camera_request_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace tether::explorer_robot {

struct MappingOptions {
  std::string out_dir, lcm_url, prefix, auth_key;
  std::string floor_plan;  // map-server YAML; empty: plan on the base's FLOOR_MAP grids
  common::Pose2 start;     // the operator's start pose
  std::optional<common::Pose2> odometry_start;  // a resumed session's odometry-only pose
  double spacing = 0.4;
  int headings = 1;
  double tracker_range = 12.0;  // m, the base laser's range
  double base_radius = 0.2;     // m
  double clearance = 0.3;       // m, the explorer's radius and a margin
  double reserve_mb = 50.0;     // free space kept on the session's disk (CaptureStore)
};
// tether-explorer's exit code when its disk is full: the captures so far are kept and the
// session resumes once there is room (the capture index is its record).
constexpr int kExitStorageFull = 3;
// Runs until the plan is done or a shutdown is asked for (0), or the disk is full
// (kExitStorageFull).
int runMapping(const MappingOptions& o);

struct SingleRobotOptions {
  std::string out_dir, lcm_url, prefix, auth_key;
  std::string floor_plan;  // map-server YAML: where the walk may go
  int walk_steps = 7;
  uint32_t seed = 1;
  common::Pose2 start;
  std::string start_sigma_text = "0.01,0.0087", view_headings_text = "0,90,180,270";
  std::string map_file;        // empty: turn to the view heading nearest the step's direction
  std::string walk_area_file;  // a map: stops only where it was learned; empty: anywhere free
  double fix_timeout_s = 10.0;
  int max_views = 4;  // look again after a rejected view (explorer_robot/README.md)
};
void runSingleRobot(const SingleRobotOptions& o);

// Writes `text` with one write() on an O_APPEND descriptor and syncs it: a line is on disk
// whole, or not at all, if the process dies.
void appendDurably(const std::string& path, const std::string& text, bool truncate = false);
// The messages both modes send: a velocity command (stop when both are 0) and a request for one
// explorer-camera image.
tether::velocity_cmd_t velocityMessage(int64_t utime, const common::VelocityCommand& c);
tether::camera_request_t imageRequestMessage(int64_t utime, int64_t request_id);

}  // namespace tether::explorer_robot
