// tether-explorer: the exploring robot. Follows the seed-spreader plan on its fused pose (EKF:
// odometry prediction, tracker updates), stops at each waypoint for a fresh tracker fix, turns
// to each capture heading, asks the camera for an image and records it (CAPTURE on LCM and the
// session directory). Publishes EXPLORER_POSE, PLAN and STATUS. Restarted on the same session
// directory it resumes the plan without duplicating or skipping captures.
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <map>
#include <optional>

#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/shutdown_signal.h"
#include "explorer_robot/capture_store.h"
#include "explorer_robot/mission.h"
#include "explorer_robot/plan_from_world.h"
#include "fusion/pose_ekf.h"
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tether-explorer: the exploring robot of a two-robot mapping session"};
  std::string world_name = "tiny", out_dir, lcm_url, prefix;
  double spacing = 0.4;
  int headings = 1;
  app.add_option("--world", world_name, "World (for the plan and the start pose)")->capture_default_str();
  app.add_option("--spacing", spacing, "Seed-spreader spacing, m")->check(CLI::Range(0.05, 5.0))->capture_default_str();
  app.add_option("--headings", headings, "Capture headings per waypoint: 1 or 4")
      ->check(CLI::IsMember({1, 4}))->capture_default_str();
  app.add_option("--out", out_dir, "Session directory: captures are written to OUT/captures")->required();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--prefix", prefix, "Channel name prefix");
  CLI11_PARSE(app, argc, argv);

  tether::common::installShutdownHandlers();
  try {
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

      tether::velocity_cmd_t cmd;
      cmd.utime = now;
      cmd.v = out.cmd.v;
      cmd.omega = out.cmd.omega;
      cmd.stop = out.cmd.v == 0.0 && out.cmd.omega == 0.0;
      node.publish(ch::kExplorerCmd, cmd);

      if (out.request_capture) {
        if (first_request < 0) first_request = next_request;
        pending_capture = out;
        const int64_t request = next_request++;
        tether::camera_request_t req;
        req.utime = now;
        req.request_id = request;
        req.camera = "explorer";
        req.action = tether::camera_request_t::CAPTURE;
        req.pan = 0.0;
        node.publish(ch::kCameraRequest, req);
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
  } catch (const std::exception& e) {
    std::cerr << "tether-explorer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
