// tether-base: the base robot process. Subscribes BASE_LASER, BASE_ODOM, BASE_CAMERA,
// EXPLORER_POSE and RELOCATION; publishes TRACKER (one per laser scan with the laser tracker,
// one per base-camera image with the helix tracker), FLOOR_MAP (its laser's map of the floor),
// RELOCATION (its side of the handshake), STATUS, CAMERA_REQUEST (while the helix tracker is in
// use: pan at the predicted explorer and capture) and, while relocating, BASE_CMD.
// All logic is in BaseTrackerNode (message time only), so replaying a session log's sensor
// channels reproduces the TRACKER messages.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "base_robot/base_tracker_node.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/laser_scan_lcm.h"
#include "common/lcm_convert.h"
#include "common/lcm_log_reader.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/number_list.h"
#include "common/occupancy_grid_lcm.h"
#include "common/param_reader.h"
#include "common/relocation.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/odometry_t.hpp"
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

// `with_beams`: the laser beams on the target too (tether-base --debug-beams); a list of a few
// hundred indices per scan, most of TRACKER's bytes, that only a person debugging looks at.
tether::tracker_t toMessage(const base_robot::TrackerReport& r, bool with_beams) {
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
    if (with_beams) m.used_beams = d.used_beams;
  } else {
    common::covToArray(Eigen::Matrix3d::Zero(), m.cov_rpt);
    common::covToArray(Eigen::Matrix3d::Zero(), m.explorer_cov);
  }
  m.num_used = static_cast<int32_t>(m.used_beams.size());
  return m;
}

// The command line.
struct Options {
  std::string lcm_url, prefix, auth_key, site_file, base_pose_text, base_sigma_text = "0,0,0",
                                                                    params_file;
  std::string tracker_mode = "laser", log_in, log_out;
  std::string helix_calibration = tracker::HelixCalibration::realisticPath(), helix_params_file;
  std::string laser_model = "accurange4000";
  int status_every = 10;
  bool debug_beams = false;
  base_robot::BaseNodeParams params;
};

void addOptions(CLI::App& app, Options& o) {
  base_robot::BaseNodeParams& params = o.params;
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or the udpm default)");
  app.add_option("--prefix", o.prefix, "prefix of every channel name");
  app.add_option("--auth-key", o.auth_key,
                 "key file authenticating the command channels (default: $TETHER_AUTH_KEY; "
                 "common/message_auth.h)");
  app.add_option("--start", o.base_pose_text,
                 "the base's world pose at start: X,Y,THETA_DEG (default: the site's first "
                 "station)");
  app.add_option("--site", o.site_file,
                 "YAML site file: the base stations in order, each a pose and optionally the "
                 "area to map from it (planner/site_file.h); without it the base chooses its "
                 "next station at the frontier of its floor map")
      ->check(CLI::ExistingFile);
  app.add_option("--base-sigma", o.base_sigma_text,
                 "standard deviations of that pose: SX,SY,STHETA_DEG (default 0,0,0)");
  app.add_option("--station", params.station, "index of the station the base starts at")
      ->capture_default_str();
  app.add_option("--tracker", o.tracker_mode,
                 "laser (helix tracker only while the laser has lost the target) | helix | both")
      ->check(CLI::IsMember({"laser", "helix", "both"}))
      ->capture_default_str();
  app.add_option("--helix-calibration", o.helix_calibration,
                 "helix tracker calibration of this base camera as mounted (tether-calibrate-helix:"
                 " lens, mount, look-up table); the default is tether-sim's realistic base "
                 "camera's, tracker/helix_calibration.yaml its ideal one; with --tracker laser a "
                 "table that cannot be loaded only disables the fallback")
      ->capture_default_str();
  app.add_option("--helix-params", o.helix_params_file,
                 "YAML file of helix tracker parameters (keys of HelixTrackerParams)");
  app.add_option("--camera-period", params.camera_period,
                 "s of message time between base-camera requests while the helix tracker is used")
      ->capture_default_str();
  app.add_option("--params", o.params_file,
                 "YAML file of laser tracker parameters (keys of LaserTrackerParams)");
  app.add_option("--laser-model", o.laser_model,
                 "the scanner the laser tracker reads: accurange4000 (the paper's, as tether-sim "
                 "simulates it by default: beams over a 0.1 s turn after the scan's stamp, 1 cm "
                 "steps) or exact (tether-sim --profile ideal); --params keys override it")
      ->check(CLI::IsMember({"accurange4000", "exact"}))
      ->capture_default_str();
  app.add_option("--gate-radius", params.gate_radius, "m, gate around the predicted explorer")
      ->capture_default_str();
  app.add_option("--fix-scans", params.fix_scans, "detections averaged for a relocation fix")
      ->capture_default_str();
  app.add_option("--status-every", o.status_every, "publish STATUS every N laser scans")
      ->capture_default_str();
  app.add_flag("--debug-beams", o.debug_beams,
               "publish TRACKER's used_beams, the laser beams found on the target (tether-view "
               "highlights them); off, TRACKER is a fifth of the size");
  app.add_option("--log", o.log_in,
                 "read BASE_LASER, BASE_ODOM, BASE_CAMERA, EXPLORER_POSE and RELOCATION from "
                 "this LCM log "
                 "instead of the bus (deterministic re-run of a recorded session)");
  app.add_option("--write", o.log_out, "with --log: write the TRACKER messages to this LCM log");
}

// The node's parameters from the options' files and texts. Throws on a bad value.
void completeParams(Options& o) {
  base_robot::BaseNodeParams& params = o.params;
  params.laser = tracker::LaserTrackerParams::forScanner(o.laser_model);
  params.mode = base_robot::trackerModeFromName(o.tracker_mode);
  try {
    params.helix_calibration = tracker::HelixCalibration::load(o.helix_calibration);
  } catch (const std::exception& e) {
    if (params.mode != base_robot::TrackerMode::kLaser) throw;
    std::cerr << "tether-base: " << e.what() << "; no helix fallback\n";
  }
  if (!o.helix_params_file.empty()) {
    common::ParamReader r = common::ParamReader::fromFile(o.helix_params_file);
    params.helix.read(r);
    r.finish();
  }
  if (!o.site_file.empty()) params.site = planner::loadSiteFile(o.site_file);
  if (!o.base_pose_text.empty()) {
    const auto v = parseList(o.base_pose_text, 3, "--start");
    params.start.pose = common::Pose2(v[0], v[1], common::deg2rad(v[2]));
  } else if (!params.site.empty()) {
    params.start.pose = params.site.at(std::max(0, params.station)).pose;
  } else {
    throw std::runtime_error(
        "the base's start pose is needed: give --start X,Y,THETA_DEG or a "
        "--site file");
  }
  const auto s = parseList(o.base_sigma_text, 3, "--base-sigma");
  params.start.cov =
      Eigen::Vector3d(s[0] * s[0], s[1] * s[1], std::pow(common::deg2rad(s[2]), 2)).asDiagonal();
  if (!o.params_file.empty()) {
    common::ParamReader r = common::ParamReader::fromFile(o.params_file);
    params.laser.read(r);
    r.finish();
  }
}

// The process around BaseTrackerNode: each message in, what the node answers out. One way out
// for every message, whichever the mode: the bus live; in log mode only TRACKER, into --write.
class BaseProcess {
 public:
  BaseProcess(base_robot::BaseTrackerNode& base, const Options& o) : base_(base), o_(o) {}

  void goLive(std::unique_ptr<common::LcmNode> node) { node_ = std::move(node); }
  void writeTrackerTo(std::unique_ptr<lcm::LogFile> out) { replay_out_ = std::move(out); }
  common::LcmNode* node() { return node_.get(); }
  int64_t scans() const { return scans_; }
  int64_t replayEvents() const { return replay_events_; }
  int64_t lastUtime() const { return last_utime_; }

  template <typename Msg>
  void publish(const char* name, const Msg& msg) {
    if (node_) {
      node_->publish(name, msg);
      return;
    }
    if (!replay_out_ || std::string(name) != ch::kTracker) return;
    std::vector<uint8_t> buf(msg.getEncodedSize());
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev{};
    ev.eventnum = replay_events_++;
    ev.timestamp = msg.utime;
    ev.channel = o_.prefix + name;
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    replay_out_->writeEvent(&ev);
  }

  void publishStatus(int64_t utime) {
    std::map<std::string, int64_t> counters = base_.counters();
    if (node_) counters.merge(common::rejectCounters(*node_));
    const auto d = counters.find("detections");
    publish(ch::kStatus,
            common::makeStatus(utime, "base", base_robot::stateName(base_.state()), base_.detail(),
                               d == counters.end() ? 0 : static_cast<int>(d->second), 0, counters));
  }

  void onImage(const tether::image_t& m) {
    last_utime_ = std::max(last_utime_, m.utime);
    cv::Mat gray;
    try {
      gray = common::decodeImage(m);
    } catch (const std::exception&) {
      base_.count("rejected_image_undecodable");
      return;
    }
    if (!(m.fx > 0) || !(m.fy > 0) || !std::isfinite(m.cx) || !std::isfinite(m.cy) ||
        !std::isfinite(m.pan)) {
      base_.count("rejected_image_bad_intrinsics");
      return;
    }
    const auto r =
        base_.onCameraImage(m.utime, gray, {m.fx, m.fy, m.cx, m.cy}, m.pan, m.request_id);
    if (r) publish(ch::kTracker, toMessage(*r, o_.debug_beams));
    if (base_.takeStateChanged()) publishStatus(m.utime);
    requestCamera(m.utime);
  }

  // A scan of either laser type (common/laser_scan_lcm.h): older logs hold float ranges.
  void onScan(const common::LaserScanMetres& m) {
    last_utime_ = std::max(last_utime_, m.utime);
    tracker::LaserScan scan;
    try {
      scan = tracker::LaserScan::uniform(m.ranges, m.angle_min, m.angle_increment, m.range_min,
                                         m.range_max);
    } catch (const std::exception&) {
      base_.count("rejected_scan_bad_angles");
      return;
    }
    ++scans_;
    if (base_.laserActive()) {
      publish(ch::kTracker, toMessage(base_.onLaserScan(m.utime, scan), o_.debug_beams));
    } else {
      base_.count("scans_unused_helix_mode");
    }
    base_.mapFloor(m.utime, scan);
    if (base_.takeStateChanged() || scans_ % o_.status_every == 0) publishStatus(m.utime);
    requestCamera(m.utime);
    publishDue(m.utime);
  }

  void onOdometry(const tether::odometry_t& m) {
    last_utime_ = std::max(last_utime_, m.utime);
    if (const auto cmd = base_.onOdometry(m.utime, common::fromLcm(m.pose))) {
      tether::velocity_cmd_t c{};
      c.utime = cmd->utime;
      c.v = cmd->v;
      c.omega = cmd->omega;
      c.stop = cmd->stop;
      publish(ch::kBaseCmd, c);
    }
    if (base_.takeStateChanged()) publishStatus(m.utime);
    requestCamera(m.utime);
    publishDue(m.utime);
  }

  void onExplorerPose(const tether::pose_estimate_t& m) {
    base_.onExplorerPose(m.utime, {common::fromLcm(m.pose), common::covFromArray(m.cov)});
    if (base_.takeStateChanged()) publishStatus(m.utime);
  }

  void onRelocation(const tether::relocation_t& m) {
    std::optional<common::ExplorerRequest> r;
    try {
      r = common::explorerRequestFromLcm(m);
    } catch (const std::invalid_argument&) {
      base_.count("rejected_relocation");
      return;
    }
    if (r && base_.onExplorerRequest(*r)) publishStatus(m.utime);
    publishDue(last_utime_);
  }

 private:
  // Asks for a base-camera image when the helix tracker wants one (live only: in log mode the
  // log's images are the answers of the recorded run).
  void requestCamera(int64_t utime) {
    const auto q = base_.cameraRequest(utime);
    if (!q || !node_) return;
    tether::camera_request_t c{};
    c.utime = q->utime;
    c.request_id = q->request_id;
    c.camera = "base";
    c.action = tether::camera_request_t::PAN_AND_CAPTURE;
    c.pan = q->pan;
    publish(ch::kCameraRequest, c);
  }
  // The handshake and the floor grid go out when due, checked on every sensor message.
  void publishDue(int64_t utime) {
    if (const auto a = base_.announcement(utime)) publish(ch::kRelocation, common::toLcm(*a));
    if (const auto g = base_.floorGrid(utime)) publish(ch::kFloorMap, common::toLcm(*g));
  }

  base_robot::BaseTrackerNode& base_;
  const Options& o_;
  std::unique_ptr<common::LcmNode> node_;     // live mode
  std::unique_ptr<lcm::LogFile> replay_out_;  // log mode: where TRACKER goes
  int64_t last_utime_ = 0, scans_ = 0, replay_events_ = 0;
};

// Every event of the log in file order, so that the result does not depend on timing.
int replayLog(BaseProcess& proc, const Options& o) {
  try {
    common::LcmLogReader in(o.log_in);
    if (!o.log_out.empty()) {
      auto out = std::make_unique<lcm::LogFile>(o.log_out, "w");
      if (!out->good()) throw std::runtime_error("cannot write LCM log '" + o.log_out + "'");
      proc.writeTrackerTo(std::move(out));
    }
    int64_t bad = 0;
    auto decode = [&](const lcm::LogEvent* ev, auto& m) {
      const bool ok = common::decodeEvent(*ev, m);
      if (!ok) ++bad;
      return ok;
    };
    while (const lcm::LogEvent* ev = in.next()) {
      if (ev->channel.rfind(o.prefix, 0) != 0) continue;
      const std::string name = ev->channel.substr(o.prefix.size());
      if (name == ch::kBaseLaser) {
        tether::laser_scan_t m;
        tether::laser_scan_f32_t old;
        if (common::decodeEvent(*ev, m)) {
          if (!common::validate(m)) proc.onScan(common::scanInMetres(m));
        } else if (decode(ev, old) && !common::validate(old)) {
          proc.onScan(common::scanInMetres(old));
        }
      } else if (name == ch::kBaseCamera) {
        tether::image_t m;
        if (decode(ev, m) && !common::validate(m)) proc.onImage(m);
      } else if (name == ch::kBaseOdom) {
        tether::odometry_t m;
        if (decode(ev, m) && !common::validate(m)) proc.onOdometry(m);
      } else if (name == ch::kExplorerPose) {
        tether::pose_estimate_t m;
        if (decode(ev, m) && !common::validate(m)) proc.onExplorerPose(m);
      } else if (name == ch::kRelocation) {
        tether::relocation_t m;
        if (decode(ev, m) && !common::validate(m)) proc.onRelocation(m);
      }
    }
    std::cerr << "tether-base: replayed " << proc.scans() << " scans from " << o.log_in << ", "
              << proc.replayEvents() << " TRACKER messages written, " << bad << " bad events\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// On the bus until a signal asks to stop.
int runLive(BaseProcess& proc, base_robot::BaseTrackerNode& base, const Options& o) {
  common::installShutdownHandlers();
  try {
    proc.goLive(std::make_unique<common::LcmNode>(o.lcm_url, o.prefix, o.auth_key));
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }
  common::LcmNode& node = *proc.node();
  // Live, only the newest scan is tracked: when the base falls behind (a loaded machine, a fast
  // simulation) it skips scans, counted, rather than answer ever later.
  std::optional<tether::laser_scan_t> pending_scan;
  node.subscribe<tether::laser_scan_t>(
      ch::kBaseLaser,
      [&](const tether::laser_scan_t& m, const std::string&) {
        if (pending_scan) base.count("scans_skipped_behind");
        pending_scan = m;
      },
      common::validateMessage<tether::laser_scan_t>);
  node.subscribe<tether::odometry_t>(
      ch::kBaseOdom, [&](const tether::odometry_t& m, const std::string&) { proc.onOdometry(m); },
      common::validateMessage<tether::odometry_t>);
  node.subscribe<tether::pose_estimate_t>(
      ch::kExplorerPose,
      [&](const tether::pose_estimate_t& m, const std::string&) { proc.onExplorerPose(m); },
      common::validateMessage<tether::pose_estimate_t>);
  node.subscribe<tether::relocation_t>(
      ch::kRelocation,
      [&](const tether::relocation_t& m, const std::string&) { proc.onRelocation(m); },
      common::validateMessage<tether::relocation_t>);
  node.subscribe<tether::image_t>(
      ch::kBaseCamera, [&](const tether::image_t& m, const std::string&) { proc.onImage(m); },
      common::validateMessage<tether::image_t>);

  const base_robot::BaseNodeParams& params = o.params;
  std::cerr << "tether-base: " << node.url() << " prefix '" << o.prefix << "', base at "
            << params.start.pose.x << ", " << params.start.pose.y << ", "
            << common::rad2deg(params.start.pose.theta) << " deg, tracker " << o.tracker_mode
            << (params.helix_calibration ? "" : " (no helix calibration)") << "\n";
  int lcm_errors = 0;
  while (!common::shutdownRequested()) {
    const int handled = node.handleAll(100);
    if (pending_scan) {
      proc.onScan(common::scanInMetres(*pending_scan));
      pending_scan.reset();
    }
    if (handled < 0) {
      if (common::shutdownRequested()) break;  // a signal interrupted the wait
      if (++lcm_errors > 100) {
        std::cerr << "tether-base: LCM keeps failing: " << node.url() << "\n";
        return 1;
      }
    }
  }
  proc.publishStatus(proc.lastUtime());
  return 0;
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
  Options o;
  addOptions(app, o);
  CLI11_PARSE(app, argc, argv);
  try {
    completeParams(o);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }
  std::optional<base_robot::BaseTrackerNode> base;
  try {
    base.emplace(o.params);
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 2;
  }
  BaseProcess proc(*base, o);
  return o.log_in.empty() ? runLive(proc, *base, o) : replayLog(proc, o);
}
