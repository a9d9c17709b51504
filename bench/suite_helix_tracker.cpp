// Suite `helix_tracker`: accuracy, detection rate and speed of the helix visual tracker
// (tracker/helix_tracker.h) on base-camera images (640x480) rendered by the simulator in the
// `hall` world (or --world), with the simulator's photometric noise (gain, offset, 2 grey levels
// per pixel), using the shipped calibration of the profile's camera: the ideal level pinhole's
// (tracker/helix_calibration.yaml) or the realistic camera's, calibrated as a user does
// (tracker/helix_calibration_realistic.yaml); a suite argument names another calibration file
// (e.g. one made with tether-calibrate-helix --sensor-off for the same sources off).
//  - sweep: the base at the world's start; the explorer at distances uniform in 1.5 .. 4.5 m
//    (bins of 0.25 m), every 5° of relative heading in each bin, at a random bearing with a
//    clear line of sight; the camera panned at the true bearing plus N(0, 3°) (tether-base
//    points it at the predicted bearing).
//    Headline keys are over this sweep.
//  - per_range: the same bins from 1.0 to 7.5 m, to show how far past 4.5 m it still works.
//  - no_target: views from random poses of the world without the explorer; every detection
//    there is false. A detection farther than 15 cm or 10° from the truth is false too.
// frames_per_s: detect() alone, one thread (cv::setNumThreads(1)), per 640x480 image.
#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <random>

#include "bench/detection_tally.h"
#include "bench/suite_registry.h"
#include "common/angle.h"
#include "common/tracker_relation.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"
#include "tracker/helix_tracker.h"

namespace tether::bench {
namespace {

using Clock = std::chrono::steady_clock;
using common::Pose2;

// The helix tracker's tolerances and, beyond the common figures, its range and bearing
// errors and the consistency of its covariance.
struct HelixTally : DetectionTally {
  double se_rho = 0, se_phi = 0, nees = 0;

  void add(const tracker::TrackerResult& r, const Pose2& truth, double secs) {
    seconds += secs;
    if (!DetectionTally::add(r, truth, 0.15, common::deg2rad(10.0))) return;
    const auto& d = *r.detection;
    const common::TrackerTriplet t = common::tripletBetween(Pose2(), truth);
    const Eigen::Vector3d e(d.triplet.rho - t.rho, common::angleDiff(d.triplet.phi, t.phi),
                            common::angleDiff(d.triplet.theta, t.theta));
    se_rho += e(0) * e(0);
    se_phi += e(1) * e(1);
    nees += e.dot(d.cov.ldlt().solve(e));
  }
  void merge(const HelixTally& o) {
    DetectionTally::merge(o);
    se_rho += o.se_rho;
    se_phi += o.se_phi;
    nees += o.nees;
  }
  nlohmann::json json() const {
    nlohmann::json j = DetectionTally::json("frames");
    const double n = std::max(detected, 1);
    j["rho_rms_cm"] = 100.0 * std::sqrt(se_rho / n);
    j["phi_rms_deg"] = common::rad2deg(std::sqrt(se_phi / n));
    j["nees_mean"] = nees / n;  // 3 when the covariance is right
    return j;
  }
};

struct Scene {
  sim::World world;
  Pose2 base;
  common::CameraIntrinsics k;
};

cv::Mat renderView(const Scene& s, const Pose2& camera, const std::vector<sim::RobotBody>& bodies,
                   std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  sim::RenderEffects fx;
  fx.gain = std::clamp(1.0 + 0.08 * n(rng), 0.6, 1.4);
  fx.offset = 6.0 * n(rng);
  fx.noise_sigma = 2.0;
  return sim::renderCamera(s.world, camera, s.world.base_camera, bodies, fx, &rng);
}

// The explorer at distance rho from the base, relative heading rel (rad), at a random bearing
// from which the whole cylinder is in view; nullopt if none is found.
std::optional<Pose2> placeExplorer(const Scene& s, double rho, double rel, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-common::kPi, common::kPi);
  const double r = s.world.explorer.radius;
  for (int attempt = 0; attempt < 200; ++attempt) {
    const double a = u(rng);
    const Eigen::Vector2d dir(std::cos(a), std::sin(a)), side(-dir.y(), dir.x());
    const Eigen::Vector2d p = s.base.translation() + rho * dir;
    if (s.world.roomAt(p) < 0 || s.world.clearance(p) < r + 0.05 || s.world.insideBox(p)) continue;
    const Eigen::Vector2d o = s.base.translation();
    if (!s.world.lineOfSight(o, p + r * side) || !s.world.lineOfSight(o, p - r * side)) continue;
    // rel is the heading relative to the base's heading (the triplet's θ).
    return Pose2(p.x(), p.y(), s.base.theta + rel);
  }
  return std::nullopt;
}

// Distances uniform in [lo, hi): a fixed distance would give every frame the same pixel
// quantisation of the stripes (the errors at one exact distance are nearly all alike).
HelixTally runRange(const Scene& s, const tracker::HelixTracker& tracker, double lo, double hi,
                    double head_step_deg, std::mt19937_64& rng) {
  HelixTally t;
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> ur(lo, hi);
  for (double h = 0; h < 360.0 - 1e-9; h += head_step_deg) {
    const auto e = placeExplorer(s, ur(rng), common::deg2rad(h), rng);
    if (!e) continue;
    const Pose2 truth = s.base.between(*e);  // base frame
    const double pan = std::atan2(truth.y, truth.x) + common::deg2rad(3.0) * n(rng);
    const sim::RobotBody b = sim::robotBody(s.world.explorer, *e, true);
    const cv::Mat img = renderView(s, s.base.compose(Pose2(0, 0, pan)), {b}, rng);
    const auto t0 = Clock::now();
    const auto r = tracker.detect(img, s.k, pan);
    t.add(r, truth, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return t;
}

nlohmann::json runHelixTracker(const BenchOptions& opt) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  Scene s;
  const std::string name = opt.world.empty() ? "hall" : opt.world;
  s.world = loadBenchWorld(name, opt);
  s.base = s.world.base_start;
  const auto ki = s.world.base_camera.intrinsics();
  s.k = {ki.fx, ki.fy, ki.cx, ki.cy};
  std::string cal_path = opt.profile == sim::SensorProfile::kRealistic
                             ? tracker::HelixCalibration::realisticPath()
                             : tracker::HelixCalibration::defaultPath();
  if (opt.args.size() > 1) {
    throw std::invalid_argument("helix_tracker: at most one argument (a calibration file)");
  }
  if (!opt.args.empty()) cal_path = opt.args.front();
  const auto cal = tracker::HelixCalibration::load(cal_path);
  const tracker::HelixTracker tracker({}, cal);
  std::mt19937_64 rng(opt.seed);
  const double head_step = opt.quick ? 30.0 : 5.0;
  nlohmann::json out;

  HelixTally sweep;
  nlohmann::json per_range = nlohmann::json::array();
  double max_range_ok = 0.0;
  bool still_ok = true;
  const double step = opt.quick ? 0.5 : 0.25;
  for (double lo = 1.0; lo < 7.5 - 1e-9; lo += step) {
    const double hi = lo + step;
    const HelixTally t = runRange(s, tracker, lo, hi, head_step, rng);
    if (lo >= 1.5 - 1e-9 && hi <= 4.5 + 1e-9) sweep.merge(t);
    nlohmann::json j = t.json();
    j["range_m"] = {lo, hi};
    per_range.push_back(j);
    // "Works": at least 90% detected, no false detection, position within 10 cm RMS.
    const bool ok = t.frames > 0 && t.detected >= 0.9 * t.frames && t.false_detections == 0 &&
                    std::sqrt(t.se_pos / std::max(t.detected, 1)) <= 0.10;
    if (lo >= 4.5 - 1e-9 && ok && still_ok) max_range_ok = hi;
    if (lo >= 4.5 - 1e-9 && !ok) still_ok = false;
    std::cerr << "helix_tracker: " << lo << ".." << hi << " m detected " << t.detected << "/"
              << t.frames << "\n";
  }
  out = sweep.json();
  out["world"] = name;
  out["sweep_ranges_m"] = {1.5, 4.5};
  out["sweep_range_step_m"] = step;
  out["sweep_heading_step_deg"] = head_step;
  out["per_range"] = per_range;
  out["max_working_range_m"] = max_range_ok;
  out["max_working_range_rule"] =
      "farthest bin end (bins continuing from 4.5 m) with >= 90% detected, no false detection "
      "and position RMS <= 10 cm";

  // Views without the explorer.
  {
    const auto [lo, hi] = s.world.bounds();
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const int n = opt.quick ? 40 : 400;
    int views = 0, found = 0;
    double secs = 0;
    std::map<std::string, int> reasons;
    while (views < n) {
      const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u01(rng),
                              lo.y() + (hi.y() - lo.y()) * u01(rng));
      if (s.world.roomAt(p) < 0 || s.world.clearance(p) < 0.3 || s.world.insideBox(p)) continue;
      const Pose2 cam(p.x(), p.y(), common::kPi * (2 * u01(rng) - 1));
      const cv::Mat img = renderView(s, cam, {}, rng);
      const auto t0 = Clock::now();
      const auto r = tracker.detect(img, s.k, 0.0);
      secs += std::chrono::duration<double>(Clock::now() - t0).count();
      ++views;
      if (r) ++found;
      ++reasons[r ? "detected" : r.reason];
    }
    out["no_target_views"] = views;
    out["no_target_false_detections"] = found;
    out["no_target_reasons"] = reasons;
    out["no_target_frames_per_s"] = secs > 0 ? views / secs : 0.0;
    out["false_detections"] = out["false_detections"].get<int>() + found;
  }
  out["targets"] = {{"position_rms_cm", 3.0}, {"heading_rms_deg", 3.0}, {"frames_per_s", 100}};
  out["paper"] = "a few cm, 3-5 deg, range 1.5-4.5 m";
  // The file's name only: the JSON is kept in the repository.
  out["calibration"] = std::filesystem::path(cal_path).filename().string();
  cv::setNumThreads(threads);
  return out;
}

const bool registered = registerSuite(
    "helix_tracker",
    "helix visual tracker on simulated 640x480 base-camera images: position/heading RMS over "
    "1.5-4.5 m and all headings, detection rate, false detections, frames/s, range to 7.5 m",
    runHelixTracker);

}  // namespace
}  // namespace tether::bench
