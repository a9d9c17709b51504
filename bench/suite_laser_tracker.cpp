// Suite `laser_tracker`: accuracy, detection rate, false detections and speed of the laser
// three-plane tracker on simulated 4096-beam scans (sim/laser_model.h) of the --profile:
// ideal (exact cast, sigma 3 mm) or realistic (the AccuRange 4000's error sources).
//  - sweep: open floor, target centre at 1 .. 11.75 m (its far fin tips stay within the 12 m
//    reach) in 0.25 m steps, relative headings every 2°, random bearings; whole-scan search.
//  - clutter: the `hall` world (or --world), base at its start, target at random free poses
//    in line of sight; whole-scan and gated search, plus scans with the target absent.
//  - moving: the sweep's open floor with the explorer driving (up to 0.5 m/s, ±1 rad/s) during
//    each scan; errors against the truth at the detection's time (the target's beams), and, to
//    show what that stamp is worth, at the scan's stamp (beam 0).
// A detection farther than 5 cm or 5° from the truth is a false detection.
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <random>

#include "bench/detection_tally.h"
#include "bench/suite_registry.h"
#include "bench/tracker_for_profile.h"
#include "common/angle.h"
#include "sim/laser_model.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"
#include "tracker/laser_target_tracker.h"

namespace tether::bench {
namespace {

using Clock = std::chrono::steady_clock;
using common::Pose2;

// The laser tracker's tolerances: beyond them a detection is a false one.
struct Tally : DetectionTally {
  void add(const tracker::TrackerResult& r, const Pose2& truth) {
    DetectionTally::add(r, truth, 0.05, common::deg2rad(5.0));
  }
  nlohmann::json json() const { return DetectionTally::json("scans"); }
};

tracker::LaserScan toScan(std::vector<float> r, const sim::LaserParams& lp) {
  return tracker::LaserScan::uniform(std::move(r), sim::laserAngleMin(), sim::laserIncrement(lp),
                                     lp.range_min, lp.range_max);
}

// The explorer driving during each scan, on the open floor.
nlohmann::json movingTarget(const BenchOptions& opt, std::mt19937_64& rng) {
  sim::World open;
  sim::applySensorProfile(open, opt.profile);
  const sim::LaserParams lp = open.laser;
  const double period = 1.0 / lp.rate_hz;
  const tracker::LaserTrackerParams tp = laserTrackerParams(opt);
  const bool skew = lp.errors.enabled && lp.errors.scan_skew;
  const tracker::LaserTargetTracker tracker(tp);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Tally at_fix, at_stamp;
  const int n = opt.quick ? 200 : 2000;
  for (int k = 0; k < n; ++k) {
    const double rho = 1.0 + 10.75 * u01(rng), bearing = common::kPi * (2 * u01(rng) - 1);
    const double v = 0.5 * u01(rng), w = 2 * u01(rng) - 1;
    const Pose2 end(rho * std::cos(bearing), rho * std::sin(bearing),
                    common::kPi * (2 * u01(rng) - 1));
    // Where it was one scan earlier (constant v, w over 0.1 s).
    const Pose2 start = end.compose(Pose2(-v * period, 0.0, -w * period));
    sim::ScanMotion m;
    m.targets_start = {start};
    m.targets_end = {end};
    const auto scan = toScan(sim::simulateLaserScan(open, m, lp, &rng), lp);
    const auto r = tracker.detect(scan);
    const double s = skew && r ? r.detection->time_offset / period : (skew ? 0.5 : 1.0);
    auto lerp = [&](double f) {
      return Pose2(start.x + f * (end.x - start.x), start.y + f * (end.y - start.y),
                   start.theta + f * common::angleDiff(end.theta, start.theta));
    };
    at_fix.add(r, lerp(s));
    at_stamp.add(r, lerp(skew ? 0.0 : 1.0));
  }
  nlohmann::json j = at_fix.json();
  j["against_truth_at_scan_stamp"] = at_stamp.json();
  j["max_speed_m_s"] = 0.5;
  j["max_turn_rad_s"] = 1.0;
  j["scan_period_s"] = tp.scan_period;
  return j;
}

// 1. Open-floor sweep of range and relative heading: the suite's top-level figures.
nlohmann::json openFloorSweep(const BenchOptions& opt, const tracker::LaserTargetTracker& tracker,
                              std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  sim::World open;  // no walls: only the target
  sim::applySensorProfile(open, opt.profile);
  const sim::LaserParams lp = open.laser;
  const double step_h = opt.quick ? 10.0 : 2.0;
  const double step_r = opt.quick ? 1.0 : 0.25;
  Tally all;
  nlohmann::json per_range = nlohmann::json::array();
  for (double rho = 1.0; rho <= 11.75 + 1e-9; rho += step_r) {
    Tally t;
    for (double h = 0; h < 360.0 - 1e-9; h += step_h) {
      const double bearing = common::kPi * (2 * u01(rng) - 1);
      const Pose2 truth(rho * std::cos(bearing), rho * std::sin(bearing),
                        common::deg2rad(h) + bearing);
      // Heading relative to the line of sight is what matters; it sweeps all values.
      const auto scan = toScan(sim::simulateLaserScan(open, Pose2(), {truth}, lp, &rng), lp);
      const auto t0 = Clock::now();
      const auto r = tracker.detect(scan);
      t.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      t.add(r, truth);
    }
    all.merge(t);
    if (std::fmod(rho + 1e-9, 1.0) < 1e-6 || rho > 11.7) {
      nlohmann::json j = t.json();
      j["range_m"] = rho;
      per_range.push_back(j);
    }
    std::cerr << "laser_tracker: sweep rho " << rho << " detected " << t.detected << "/" << t.frames
              << "\n";
  }
  nlohmann::json out = all.json();
  out["sweep_ranges_m"] = {1.0, 11.75};
  out["sweep_heading_step_deg"] = step_h;
  out["sweep_range_step_m"] = step_r;
  out["per_range"] = per_range;
  out["scans_per_s_whole_scan_open"] = out["scans_per_s"];
  return out;
}

// What the clutter part found.
struct ClutterTally {
  Tally whole, gated;
  int empty_scans = 0, empty_false = 0;
  double empty_seconds = 0;
  int placed = 0;
};

// The target at random free poses in line of sight of the base: whole-scan and gated search,
// and the same view without the target (anything found is false).
void clutterWithTarget(const sim::World& world, int n, const tracker::LaserTargetTracker& tracker,
                       std::mt19937_64& rng, ClutterTally* c) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const sim::LaserParams lp = world.laser;
  const Pose2 base = world.base_start;
  const auto [lo, hi] = world.bounds();
  int attempts = 0;
  while (c->placed < n && attempts < 100 * n) {
    ++attempts;
    const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u01(rng),
                            lo.y() + (hi.y() - lo.y()) * u01(rng));
    const double d = (p - base.translation()).norm();
    if (d < 1.0 || d > 11.75 || world.roomAt(p) < 0 || world.clearance(p) < 0.35 ||
        world.insideBox(p) || !world.lineOfSight(base.translation(), p)) {
      continue;
    }
    ++c->placed;
    const Pose2 truth_w(p.x(), p.y(), common::kPi * (2 * u01(rng) - 1));
    const Pose2 truth = base.between(truth_w);  // in the laser (base) frame
    const auto scan = toScan(sim::simulateLaserScan(world, base, {truth_w}, lp, &rng), lp);
    auto t0 = Clock::now();
    const auto r = tracker.detect(scan);
    c->whole.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    c->whole.add(r, truth);
    // Gated as when tracking: predicted 10-20 cm off.
    tracker::LaserPrediction pred;
    const double a = 2 * common::kPi * u01(rng);
    pred.position =
        truth.translation() + (0.1 + 0.1 * u01(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a));
    pred.gate_radius = 0.5;
    t0 = Clock::now();
    const auto rg = tracker.detect(scan, pred);
    c->gated.seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    c->gated.add(rg, truth);
    const auto es = toScan(sim::simulateLaserScan(world, base, {}, lp, &rng), lp);
    t0 = Clock::now();
    const bool found = static_cast<bool>(tracker.detect(es));
    c->empty_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++c->empty_scans;
    c->empty_false += found ? 1 : 0;
  }
}

// Scans without the target from random base poses (other views of the clutter).
void clutterWithoutTarget(const sim::World& world, int n,
                          const tracker::LaserTargetTracker& tracker, std::mt19937_64& rng,
                          ClutterTally* c) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const sim::LaserParams lp = world.laser;
  const auto [lo, hi] = world.bounds();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u01(rng),
                            lo.y() + (hi.y() - lo.y()) * u01(rng));
    if (world.roomAt(p) < 0 || world.clearance(p) < 0.3 || world.insideBox(p)) continue;
    const Pose2 b(p.x(), p.y(), common::kPi * (2 * u01(rng) - 1));
    const auto es = toScan(sim::simulateLaserScan(world, b, {}, lp, &rng), lp);
    ++c->empty_scans;
    c->empty_false += tracker.detect(es) ? 1 : 0;
  }
}

// 2. Clutter: a furnished world, whole-scan and gated, and scans without the target; into
// out["clutter"], and the suite's false detections and tracking speed.
void clutter(const BenchOptions& opt, const tracker::LaserTargetTracker& tracker,
             std::mt19937_64& rng, nlohmann::json* out) {
  const std::string name = opt.world.empty() ? "hall" : opt.world;
  const sim::World world = loadBenchWorld(name, opt);
  ClutterTally t;
  clutterWithTarget(world, opt.quick ? 100 : 1500, tracker, rng, &t);
  clutterWithoutTarget(world, opt.quick ? 50 : 500, tracker, rng, &t);
  nlohmann::json c;
  c["world"] = name;
  c["whole_scan"] = t.whole.json();
  c["gated"] = t.gated.json();
  c["no_target_scans"] = t.empty_scans;
  c["no_target_false_detections"] = t.empty_false;
  c["no_target_scans_per_s"] = t.empty_seconds > 0 ? (t.placed / t.empty_seconds) : 0.0;
  (*out)["clutter"] = c;
  (*out)["false_detections"] = (*out)["false_detections"].get<int>() + t.whole.false_detections +
                               t.gated.false_detections + t.empty_false;
  (*out)["scans_per_s"] = t.gated.seconds > 0 ? t.gated.frames / t.gated.seconds : 0.0;
  (*out)["scans_per_s_whole_scan"] = t.whole.seconds > 0 ? t.whole.frames / t.whole.seconds : 0.0;
  (*out)["scans_per_s_note"] =
      "scans_per_s: tracking mode (gated by a prediction, as tether-base runs); "
      "scans_per_s_whole_scan: no prediction, whole 4096-beam scan in the furnished world";
}

nlohmann::json runLaserTracker(const BenchOptions& opt) {
  const tracker::LaserTargetTracker tracker(laserTrackerParams(opt));
  std::mt19937_64 rng(opt.seed);
  nlohmann::json out = openFloorSweep(opt, tracker, rng);
  clutter(opt, tracker, rng, &out);
  out["moving"] = movingTarget(opt, rng);
  // The targets for the realistic profile (the paper's figures).
  out["targets_realistic"] = {{"position_rms_cm", 0.5},
                              {"heading_rms_deg", 1.0},
                              {"detection_rate", 0.98},
                              {"false_detections", 0}};
  out["targets"] = {{"position_rms_cm", 0.3},
                    {"heading_rms_deg", 0.5},
                    {"detection_rate", 0.99},
                    {"false_detections", 0},
                    {"scans_per_s", 2000}};
  return out;
}

const bool registered = registerSuite(
    "laser_tracker",
    "laser three-plane tracker: accuracy over 1-12 m and all headings, false detections, scans/s",
    runLaserTracker);

}  // namespace
}  // namespace tether::bench
