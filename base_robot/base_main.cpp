// tether-base: the stationary base robot. Runs the laser three-plane tracker on every scan,
// publishes TRACKER ([ρ φ θ] with covariance, its own pose, the explorer's pose by eq. 1.1) and
// STATUS; moves to the next base station when the explorer asks for it and re-estimates its own
// pose from the stationary explorer. With --log it reads a recorded session instead of the bus
// and writes the TRACKER messages it computes to --write, deterministically.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "base_robot/base_tracking.h"
#include "common/channels.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/shutdown_signal.h"
#include "sim/world.h"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace ch = tether::common::channels;
using tether::base_robot::BaseTracking;
using tether::common::Pose2;

namespace {

tether::tracker_t toMessage(const tether::base_robot::TrackingReport& r) {
  tether::tracker_t m{};
  m.utime = r.utime;
  m.method = tether::tracker_t::LASER;
  m.valid = r.valid;
  m.reason = r.reason;
  m.base_pose = tether::common::toLcm(r.base.pose);
  tether::common::covToArray(r.base.cov, m.base_cov);
  if (r.valid) {
    m.rho = r.detection.triplet.rho;
    m.phi = r.detection.triplet.phi;
    m.theta = r.detection.triplet.theta;
    tether::common::covToArray(r.detection.cov, m.cov_rpt);
    m.quality = r.detection.quality;
    m.explorer_pose = tether::common::toLcm(r.explorer.pose);
    tether::common::covToArray(r.explorer.cov, m.explorer_cov);
    m.used_beams = r.detection.used_beams;
  }
  m.num_used = static_cast<int32_t>(m.used_beams.size());
  return m;
}

// The logic shared by the live and the log-reading modes: one handler per input channel.
class BaseNode {
 public:
  BaseNode(const tether::common::PoseWithCovariance& start) : tracking_(start) {}

  template <typename Publish>
  void onScan(const tether::laser_scan_t& m, Publish&& publish) {
    ++counters_["scans"];
    tether::tracker::LaserScan scan;
    try {
      scan = tether::tracker::LaserScan::uniform(m.ranges, m.angle_min, m.angle_increment,
                                                 m.range_min, m.range_max);
    } catch (const std::exception&) {
      ++counters_["scans_bad"];
      return;
    }
    const auto report = tracking_.onScan(m.utime, scan);
    if (report.valid) ++counters_["detections"];
    now_ = std::max(now_, m.utime);
    publish(ch::kTracker, toMessage(report));
  }
  void onOdometry(const tether::odometry_t& m) {
    now_ = std::max(now_, m.utime);
    tracking_.onOdometry(m.utime, tether::common::fromLcm(m.pose));
  }
  void onExplorerPose(const tether::pose_estimate_t& m) {
    tracking_.onExplorerEstimate(m.utime, {tether::common::fromLcm(m.pose), tether::common::covFromArray(m.cov)});
  }
  void onPlan(const tether::plan_t& m) {
    stations_.clear();
    for (const auto& s : m.base_stations) stations_.push_back(tether::common::fromLcm(s));
  }
  void onExplorerStatus(const tether::status_t& m) {
    if (m.process != "explorer" || m.state != "waiting_for_base") return;
    const auto pos = m.detail.find("leg=");
    if (pos == std::string::npos) return;
    const int leg = std::atoi(m.detail.c_str() + pos + 4);
    if (leg == tracking_.station() || leg < 0 || leg >= static_cast<int>(stations_.size())) return;
    tracking_.relocate(leg, stations_[leg]);
  }

  tether::status_t status() {
    tether::status_t s{};
    s.utime = now_;
    s.process = "base";
    s.state = BaseTracking::stateName(tracking_.state());
    std::ostringstream d;
    d << "station=" << tracking_.station();
    s.detail = d.str();
    std::map<std::string, int64_t> all = counters_;
    for (const auto& [k, v] : tracking_.rejections()) all["rejected_" + k] = v;
    all["relocations"] = tracking_.relocations();
    for (const auto& [k, v] : all) {
      s.counter_names.push_back(k);
      s.counter_values.push_back(v);
    }
    s.num_counters = static_cast<int32_t>(all.size());
    return s;
  }
  tether::velocity_cmd_t command() const {
    tether::velocity_cmd_t c{};
    c.utime = now_;
    c.v = tracking_.command().v;
    c.omega = tracking_.command().omega;
    c.stop = c.v == 0.0 && c.omega == 0.0;
    return c;
  }
  bool moving() const { return tracking_.state() == BaseTracking::State::kRelocating; }
  int64_t now() const { return now_; }
  std::map<std::string, int64_t>& counters() { return counters_; }

 private:
  BaseTracking tracking_;
  std::vector<Pose2> stations_;
  std::map<std::string, int64_t> counters_;
  int64_t now_ = 0;
};

template <typename Msg>
bool decodeEvent(const lcm::LogEvent* ev, Msg& m) {
  return m.decode(ev->data, 0, ev->datalen) == ev->datalen && !tether::common::validate(m);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tether-base: the base robot's tracker of the explorer (the virtual tether)"};
  std::string world_name = "tiny", tracker = "laser", lcm_url, prefix, log_in, log_out;
  std::vector<double> base_pose;
  app.add_option("--world", world_name, "World (for the base's start pose)")->capture_default_str();
  app.add_option("--base-pose", base_pose, "Start pose x,y,theta (m, m, rad) instead of the world's")
      ->delimiter(',')->expected(3);
  app.add_option("--tracker", tracker, "Tracker: laser (helix and both need the helix tracker)")
      ->check(CLI::IsMember({"laser", "helix", "both"}))->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--prefix", prefix, "Channel name prefix");
  app.add_option("--log", log_in, "Read sensor channels from this LCM log instead of the bus");
  app.add_option("--write", log_out, "With --log: write the TRACKER messages to this LCM log");
  CLI11_PARSE(app, argc, argv);
  if (tracker != "laser") {
    std::cerr << "tether-base: --tracker " << tracker << " is not available: only the laser tracker is built in\n";
    return 2;
  }

  try {
    tether::common::PoseWithCovariance start;
    if (base_pose.size() == 3) {
      start.pose = Pose2(base_pose[0], base_pose[1], base_pose[2]);
    } else {
      start.pose = tether::sim::loadWorld(world_name).base_start;
    }
    // The base's start pose is the map's origin, known; a tiny covariance keeps matrices regular.
    start.cov = Eigen::Vector3d(1e-8, 1e-8, 1e-8).asDiagonal();
    BaseNode base(start);

    if (!log_in.empty()) {
      lcm::LogFile in(log_in, "r");
      if (!in.good()) throw std::runtime_error("cannot open LCM log " + log_in);
      std::unique_ptr<lcm::LogFile> out;
      if (!log_out.empty()) {
        out = std::make_unique<lcm::LogFile>(log_out, "w");
        if (!out->good()) throw std::runtime_error("cannot write LCM log " + log_out);
      }
      int64_t written = 0;
      auto publish = [&](const char* name, const tether::tracker_t& m) {
        if (!out) return;
        std::vector<uint8_t> buf(m.getEncodedSize());
        m.encode(buf.data(), 0, static_cast<int>(buf.size()));
        lcm::LogEvent ev{};
        ev.eventnum = written++;
        ev.timestamp = m.utime;
        ev.channel = prefix + name;
        ev.datalen = static_cast<int32_t>(buf.size());
        ev.data = buf.data();
        out->writeEvent(&ev);
      };
      int64_t bad = 0;
      while (const lcm::LogEvent* ev = in.readNextEvent()) {
        if (ev->channel.rfind(prefix, 0) != 0) continue;
        const std::string name = ev->channel.substr(prefix.size());
        if (name == ch::kBaseLaser) {
          tether::laser_scan_t m;
          if (decodeEvent(ev, m)) base.onScan(m, publish); else ++bad;
        } else if (name == ch::kBaseOdom) {
          tether::odometry_t m;
          if (decodeEvent(ev, m)) base.onOdometry(m); else ++bad;
        } else if (name == ch::kExplorerPose) {
          tether::pose_estimate_t m;
          if (decodeEvent(ev, m)) base.onExplorerPose(m); else ++bad;
        } else if (name == ch::kPlan) {
          tether::plan_t m;
          if (m.decode(ev->data, 0, ev->datalen) == ev->datalen) base.onPlan(m); else ++bad;
        } else if (name == ch::kStatus) {
          tether::status_t m;
          if (m.decode(ev->data, 0, ev->datalen) == ev->datalen) base.onExplorerStatus(m); else ++bad;
        }
      }
      std::cerr << "tether-base: " << base.counters()["scans"] << " scans, "
                << base.counters()["detections"] << " detections, " << written
                << " TRACKER messages written, " << bad << " bad events\n";
      return 0;
    }

    tether::common::installShutdownHandlers();
    tether::common::LcmNode node(lcm_url, prefix);
    auto publish = [&](const char* name, const tether::tracker_t& m) { node.publish(name, m); };
    // Live, only the newest scan is tracked: when the base falls behind (a loaded machine, a
    // fast simulation) it skips scans rather than answer ever later. A log is read in full.
    std::optional<tether::laser_scan_t> pending_scan;
    node.subscribe<tether::laser_scan_t>(
        ch::kBaseLaser,
        [&](const tether::laser_scan_t& m, const std::string&) {
          if (pending_scan) ++base.counters()["scans_skipped"];
          pending_scan = m;
        },
        tether::common::validateMessage<tether::laser_scan_t>);
    node.subscribe<tether::odometry_t>(
        ch::kBaseOdom,
        [&](const tether::odometry_t& m, const std::string&) {
          base.onOdometry(m);
          if (base.moving()) node.publish(ch::kBaseCmd, base.command());
        },
        tether::common::validateMessage<tether::odometry_t>);
    node.subscribe<tether::pose_estimate_t>(
        ch::kExplorerPose, [&](const tether::pose_estimate_t& m, const std::string&) { base.onExplorerPose(m); },
        tether::common::validateMessage<tether::pose_estimate_t>);
    node.subscribe<tether::plan_t>(ch::kPlan, [&](const tether::plan_t& m, const std::string&) { base.onPlan(m); });
    node.subscribe<tether::status_t>(ch::kStatus,
                                     [&](const tether::status_t& m, const std::string&) { base.onExplorerStatus(m); });

    int64_t last_status = 0;
    bool was_moving = false;
    while (!tether::common::shutdownRequested()) {
      node.handleAll(100);
      if (pending_scan) {
        base.onScan(*pending_scan, publish);
        pending_scan.reset();
      }
      if (was_moving && !base.moving()) node.publish(ch::kBaseCmd, base.command());  // a clean stop
      was_moving = base.moving();
      if (base.now() - last_status >= 500000) {
        last_status = base.now();
        base.counters()["bad_messages"] = node.badMessageCount();
        node.publish(ch::kStatus, base.status());
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-base: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
