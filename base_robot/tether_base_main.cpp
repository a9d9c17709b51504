// tether-base: the base robot process. Subscribes BASE_LASER, BASE_ODOM, BASE_CAMERA,
// EXPLORER_POSE and RELOCATION; publishes TRACKER (one per laser scan with the laser tracker,
// one per base-camera image with the helix tracker), FLOOR_MAP (its laser's map of the floor),
// RELOCATION (its side of the handshake), STATUS, CAMERA_REQUEST (while the helix tracker is in
// use: pan at the predicted explorer and capture) and, while relocating, BASE_CMD.
// All logic is in BaseTrackerNode (message time only), so replaying a session log's sensor
// channels reproduces the TRACKER messages.
#include <CLI/CLI.hpp>

#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <iostream>
#include <sstream>

#include "base_robot/base_tracker_node.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/number_list.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "common/param_reader.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/relocation_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace ch = tether::common::channels;
using namespace tether;

namespace {

std::vector<double> parseList(const std::string& text, size_t n, const std::string& option) {
  try {
    return common::parseNumberList(text, n, option);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, e.what());
  }
}

tether::tracker_t toMessage(const base_robot::TrackerReport& r) {
  tether::tracker_t m{};
  m.utime = r.utime;
  m.method = r.method == base_robot::TrackerMethod::kHelix ? tether::tracker_t::HELIX
                                                            : tether::tracker_t::LASER;
  m.valid = r.valid;
  m.reason = r.reason;
  common::covToArray(r.base.cov, m.base_cov);
  m.base_pose = common::toLcm(r.base.pose);
  if (r.valid) {
    const auto& d = r.detection;
    m.rho = d.triplet.rho;
    m.phi = d.triplet.phi;
    m.theta = d.triplet.theta;
    common::covToArray(d.cov, m.cov_rpt);
    m.quality = d.quality;
    m.explorer_pose = common::toLcm(r.explorer.pose);
    common::covToArray(r.explorer.cov, m.explorer_cov);
    m.used_beams = d.used_beams;
  } else {
    common::covToArray(Eigen::Matrix3d::Zero(), m.cov_rpt);
    common::covToArray(Eigen::Matrix3d::Zero(), m.explorer_cov);
  }
  m.num_used = static_cast<int32_t>(m.used_beams.size());
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-base: the base robot. Tracks the explorer's three-plane target in every BASE_LASER "
      "scan, publishes TRACKER (triplet, base pose, explorer pose by eq. 1.1), maps the floor "
      "with its laser while it stands at a station (FLOOR_MAP), and relocates to the next "
      "station when the explorer asks (RELOCATION; protocol: base_robot/README.md). Stations "
      "come from --site, or without one the base chooses each next one at the frontier of its "
      "floor map."};
  std::string lcm_url, prefix, site_file, base_pose_text, base_sigma_text = "0,0,0", params_file;
  std::string tracker_mode = "laser", log_in, log_out;
  std::string helix_calibration = tracker::HelixCalibration::realisticPath(), helix_params_file;
  int status_every = 10;
  base_robot::BaseNodeParams params;
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or the udpm default)");
  app.add_option("--prefix", prefix, "prefix of every channel name");
  app.add_option("--start", base_pose_text,
                 "the base's world pose at start: X,Y,THETA_DEG (default: the site's first "
                 "station)");
  app.add_option("--site", site_file,
                 "YAML site file: the base stations in order, each a pose and optionally the "
                 "area to map from it (planner/site_file.h); without it the base chooses its "
                 "next station at the frontier of its floor map")
      ->check(CLI::ExistingFile);
  app.add_option("--base-sigma", base_sigma_text,
                 "standard deviations of that pose: SX,SY,STHETA_DEG (default 0,0,0)");
  app.add_option("--station", params.station, "index of the station the base starts at")
      ->capture_default_str();
  app.add_option("--tracker", tracker_mode,
                 "laser (helix tracker only while the laser has lost the target) | helix | both")
      ->check(CLI::IsMember({"laser", "helix", "both"}))
      ->capture_default_str();
  app.add_option("--helix-calibration", helix_calibration,
                 "helix tracker calibration of this base camera as mounted (tether-calibrate-helix:"
                 " lens, mount, look-up table); the default is tether-sim's realistic base "
                 "camera's, tracker/helix_calibration.yaml its ideal one; with --tracker laser a "
                 "table that cannot be loaded only disables the fallback")
      ->capture_default_str();
  app.add_option("--helix-params", helix_params_file,
                 "YAML file of helix tracker parameters (keys of HelixTrackerParams)");
  app.add_option("--camera-period", params.camera_period,
                 "s of message time between base-camera requests while the helix tracker is used")
      ->capture_default_str();
  app.add_option("--params", params_file,
                 "YAML file of laser tracker parameters (keys of LaserTrackerParams)");
  std::string laser_model = "accurange4000";
  app.add_option("--laser-model", laser_model,
                 "the scanner the laser tracker reads: accurange4000 (the paper's, as tether-sim "
                 "simulates it by default: beams over a 0.1 s turn after the scan's stamp, 1 cm "
                 "steps) or exact (tether-sim --profile ideal); --params keys override it")
      ->check(CLI::IsMember({"accurange4000", "exact"}))
      ->capture_default_str();
  app.add_option("--gate-radius", params.gate_radius, "m, gate around the predicted explorer")
      ->capture_default_str();
  app.add_option("--fix-scans", params.fix_scans, "detections averaged for a relocation fix")
      ->capture_default_str();
  app.add_option("--status-every", status_every, "publish STATUS every N laser scans")
      ->capture_default_str();
  app.add_option("--log", log_in,
                 "read BASE_LASER, BASE_ODOM, BASE_CAMERA, EXPLORER_POSE and RELOCATION from "
                 "this LCM log "
                 "instead of the bus (deterministic re-run of a recorded session)");
  app.add_option("--write", log_out, "with --log: write the TRACKER messages to this LCM log");
  CLI11_PARSE(app, argc, argv);

  try {
    params.laser = tracker::LaserTrackerParams::forScanner(laser_model);
    params.mode = base_robot::trackerModeFromName(tracker_mode);
    try {
      params.helix_calibration = tracker::HelixCalibration::load(helix_calibration);
    } catch (const std::exception& e) {
      if (params.mode != base_robot::TrackerMode::kLaser) throw;
      std::cerr << "tether-base: " << e.what() << "; no helix fallback\n";
    }
    if (!helix_params_file.empty()) {
      common::ParamReader r = common::ParamReader::fromFile(helix_params_file);
      params.helix.read(r);
      r.finish();
    }
    if (!site_file.empty()) params.site = planner::loadSiteFile(site_file);
    if (!base_pose_text.empty()) {
      const auto v = parseList(base_pose_text, 3, "--start");
      params.start.pose = common::Pose2(v[0], v[1], common::deg2rad(v[2]));
    } else if (!params.site.empty()) {
      params.start.pose = params.site.at(std::max(0, params.station)).pose;
    } else {
      throw std::runtime_error("the base's start pose is needed: give --start X,Y,THETA_DEG or a "
                               "--site file");
    }
    const auto s = parseList(base_sigma_text, 3, "--base-sigma");
    params.start.cov = Eigen::Vector3d(s[0] * s[0], s[1] * s[1],
                                       std::pow(common::deg2rad(s[2]), 2))
                           .asDiagonal();
    if (!params_file.empty()) {
      common::ParamReader r = common::ParamReader::fromFile(params_file);
      params.laser.read(r);
      r.finish();
    }
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }

  std::optional<base_robot::BaseTrackerNode> base_node;
  try {
    base_node.emplace(params);
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }
  base_robot::BaseTrackerNode& base = *base_node;
  int64_t last_utime = 0;
  int64_t scans = 0;
  std::unique_ptr<common::LcmNode> node;       // live mode
  std::unique_ptr<lcm::LogFile> replay_out;   // log mode: where TRACKER goes
  int64_t replay_events = 0;

  // One way out for every message, whichever the mode: the bus live; in log mode only TRACKER,
  // into --write.
  auto publish = [&](const char* name, const auto& msg) {
    if (node) {
      node->publish(name, msg);
      return;
    }
    if (!replay_out || std::string(name) != ch::kTracker) return;
    std::vector<uint8_t> buf(msg.getEncodedSize());
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev{};
    ev.eventnum = replay_events++;
    ev.timestamp = msg.utime;
    ev.channel = prefix + name;
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    replay_out->writeEvent(&ev);
  };

  auto publishStatus = [&](int64_t utime) {
    std::map<std::string, int64_t> counters = base.counters();
    if (node) {
      for (const auto& [k, v] : node->decodeErrors()) counters["undecodable_" + k] = v;
      for (const auto& [k, v] : node->invalidMessages()) counters["invalid_" + k] = v;
    }
    const auto d = counters.find("detections");
    publish(ch::kStatus, common::makeStatus(utime, "base", base_robot::stateName(base.state()),
                                            base.detail(),
                                            d == counters.end() ? 0 : static_cast<int>(d->second),
                                            0, counters));
  };

  // Asks for a base-camera image when the helix tracker wants one (live only: in log mode the
  // log's images are the answers of the recorded run).
  auto requestCamera = [&](int64_t utime) {
    const auto q = base.cameraRequest(utime);
    if (!q || !node) return;
    tether::camera_request_t c{};
    c.utime = q->utime;
    c.request_id = q->request_id;
    c.camera = "base";
    c.action = tether::camera_request_t::PAN_AND_CAPTURE;
    c.pan = q->pan;
    publish(ch::kCameraRequest, c);
  };
  auto onImage = [&](const tether::image_t& m) {
    last_utime = std::max(last_utime, m.utime);
    cv::Mat gray;
    try {
      gray = common::decodeImage(m);
    } catch (const std::exception&) {
      base.count("rejected_image_undecodable");
      return;
    }
    if (!(m.fx > 0) || !(m.fy > 0) || !std::isfinite(m.cx) || !std::isfinite(m.cy) ||
        !std::isfinite(m.pan)) {
      base.count("rejected_image_bad_intrinsics");
      return;
    }
    const auto r = base.onCameraImage(m.utime, gray, {m.fx, m.fy, m.cx, m.cy}, m.pan,
                                      m.request_id);
    if (r) publish(ch::kTracker, toMessage(*r));
    if (base.takeStateChanged()) publishStatus(m.utime);
    requestCamera(m.utime);
  };

  // The handshake and the floor grid go out when due, checked on every sensor message.
  auto publishDue = [&](int64_t utime) {
    if (const auto a = base.announcement(utime)) publish(ch::kRelocation, common::toLcm(*a));
    if (const auto g = base.floorGrid(utime)) publish(ch::kFloorMap, common::toLcm(*g));
  };
  auto onScan = [&](const tether::laser_scan_t& m) {
    last_utime = std::max(last_utime, m.utime);
    tracker::LaserScan scan;
    try {
      scan = tracker::LaserScan::uniform(m.ranges, m.angle_min, m.angle_increment, m.range_min,
                                         m.range_max);
    } catch (const std::exception&) {
      base.count("rejected_scan_bad_angles");
      return;
    }
    ++scans;
    if (base.laserActive()) {
      publish(ch::kTracker, toMessage(base.onLaserScan(m.utime, scan)));
    } else {
      base.count("scans_unused_helix_mode");
    }
    base.mapFloor(m.utime, scan);
    if (base.takeStateChanged() || scans % status_every == 0) publishStatus(m.utime);
    requestCamera(m.utime);
    publishDue(m.utime);
  };
  auto onOdometry = [&](const tether::odometry_t& m) {
    last_utime = std::max(last_utime, m.utime);
    if (const auto cmd = base.onOdometry(m.utime, common::fromLcm(m.pose))) {
      tether::velocity_cmd_t c{};
      c.utime = cmd->utime;
      c.v = cmd->v;
      c.omega = cmd->omega;
      c.stop = cmd->stop;
      publish(ch::kBaseCmd, c);
    }
    if (base.takeStateChanged()) publishStatus(m.utime);
    requestCamera(m.utime);
    publishDue(m.utime);
  };
  auto onExplorerPose = [&](const tether::pose_estimate_t& m) {
    base.onExplorerPose(m.utime, {common::fromLcm(m.pose), common::covFromArray(m.cov)});
    if (base.takeStateChanged()) publishStatus(m.utime);
  };
  auto onRelocation = [&](const tether::relocation_t& m) {
    std::optional<common::ExplorerRequest> r;
    try {
      r = common::explorerRequestFromLcm(m);
    } catch (const std::invalid_argument&) {
      base.count("rejected_relocation");
      return;
    }
    if (r && base.onExplorerRequest(*r)) publishStatus(m.utime);
    publishDue(last_utime);
  };

  if (!log_in.empty()) {
    // Every event of the log in file order, so that the result does not depend on timing.
    try {
      lcm::LogFile in(log_in, "r");
      if (!in.good()) throw std::runtime_error("cannot open LCM log '" + log_in + "'");
      if (!log_out.empty()) {
        replay_out = std::make_unique<lcm::LogFile>(log_out, "w");
        if (!replay_out->good()) throw std::runtime_error("cannot write LCM log '" + log_out + "'");
      }
      int64_t bad = 0;
      auto decode = [&](const lcm::LogEvent* ev, auto& m) {
        bool ok = false;
        try {  // a corrupt event can make the generated decoder throw
          ok = m.decode(ev->data, 0, ev->datalen) == ev->datalen;
        } catch (const std::exception&) {
          ok = false;
        }
        if (!ok) ++bad;
        return ok;
      };
      while (const lcm::LogEvent* ev = in.readNextEvent()) {
        if (ev->channel.rfind(prefix, 0) != 0) continue;
        const std::string name = ev->channel.substr(prefix.size());
        if (name == ch::kBaseLaser) {
          tether::laser_scan_t m;
          if (decode(ev, m) && !common::validate(m)) onScan(m);
        } else if (name == ch::kBaseCamera) {
          tether::image_t m;
          if (decode(ev, m) && !common::validate(m)) onImage(m);
        } else if (name == ch::kBaseOdom) {
          tether::odometry_t m;
          if (decode(ev, m) && !common::validate(m)) onOdometry(m);
        } else if (name == ch::kExplorerPose) {
          tether::pose_estimate_t m;
          if (decode(ev, m) && !common::validate(m)) onExplorerPose(m);
        } else if (name == ch::kRelocation) {
          tether::relocation_t m;
          if (decode(ev, m)) onRelocation(m);
        }
      }
      std::cerr << "tether-base: replayed " << scans << " scans from " << log_in << ", "
                << replay_events << " TRACKER messages written, " << bad << " bad events\n";
    } catch (const std::exception& e) {
      std::cerr << "tether-base: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }

  common::installShutdownHandlers();
  try {
    node = std::make_unique<common::LcmNode>(lcm_url, prefix);
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }
  // Live, only the newest scan is tracked: when the base falls behind (a loaded machine, a fast
  // simulation) it skips scans, counted, rather than answer ever later.
  std::optional<tether::laser_scan_t> pending_scan;
  node->subscribe<tether::laser_scan_t>(
      ch::kBaseLaser,
      [&](const tether::laser_scan_t& m, const std::string&) {
        if (pending_scan) base.count("scans_skipped_behind");
        pending_scan = m;
      },
      common::validateMessage<tether::laser_scan_t>);
  node->subscribe<tether::odometry_t>(
      ch::kBaseOdom, [&](const tether::odometry_t& m, const std::string&) { onOdometry(m); },
      common::validateMessage<tether::odometry_t>);
  node->subscribe<tether::pose_estimate_t>(
      ch::kExplorerPose, [&](const tether::pose_estimate_t& m, const std::string&) { onExplorerPose(m); },
      common::validateMessage<tether::pose_estimate_t>);
  node->subscribe<tether::relocation_t>(
      ch::kRelocation, [&](const tether::relocation_t& m, const std::string&) { onRelocation(m); });
  node->subscribe<tether::image_t>(
      ch::kBaseCamera, [&](const tether::image_t& m, const std::string&) { onImage(m); },
      common::validateMessage<tether::image_t>);

  std::cerr << "tether-base: " << node->url() << " prefix '" << prefix << "', base at "
            << params.start.pose.x << ", " << params.start.pose.y << ", "
            << common::rad2deg(params.start.pose.theta) << " deg, tracker " << tracker_mode
            << (params.helix_calibration ? "" : " (no helix calibration)") << "\n";
  int lcm_errors = 0;
  while (!common::shutdownRequested()) {
    const int handled = node->handleAll(100);
    if (pending_scan) {
      onScan(*pending_scan);
      pending_scan.reset();
    }
    if (handled < 0) {
      if (common::shutdownRequested()) break;  // a signal interrupted the wait
      if (++lcm_errors > 100) {
        std::cerr << "tether-base: LCM keeps failing: " << node->url() << "\n";
        return 1;
      }
    }
  }
  publishStatus(last_utime);
  return 0;
}
