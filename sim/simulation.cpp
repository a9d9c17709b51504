#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "common/angle.h"
#include "sim/geometry2d.h"

namespace tether::sim {

using common::Pose2;

const char* robotName(RobotId id) { return id == RobotId::kBase ? "base" : "explorer"; }

namespace {
std::mt19937_64 stream(uint64_t seed, uint64_t id) {
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(id)};
  return std::mt19937_64(seq);
}
}  // namespace

Simulation::Simulation(World world, const SimulationOptions& options)
    : world_(std::move(world)),
      options_(options),
      segments_(world_.blockingSegments()),
      utime_(std::max(options.start_utime, options.resume_utime)),
      step_us_(static_cast<int64_t>(std::llround(1e6 / options.physics_rate_hz))),
      rng_drive_(stream(options.seed, 1)),
      rng_odom_(stream(options.seed, 2)),
      rng_laser_(stream(options.seed, 3)),
      rng_camera_(stream(options.seed, 4)) {
  robots_.emplace_back(world_.base, world_.base_start);
  robots_.emplace_back(world_.explorer, world_.explorer_start);
  for (auto& r : robots_) r.last_sample_utime = utime_;
  recordPoses();
}

void Simulation::recordPoses() {
  history_.push_back({utime_, truePose(RobotId::kBase), truePose(RobotId::kExplorer)});
  // Two seconds are more than any scan lasts.
  while (history_.size() > 2 && history_.front().utime < utime_ - 2000000) history_.pop_front();
}

Pose2 Simulation::truePoseAt(RobotId id, int64_t t) const {
  auto pick = [id](const PastPoses& p) { return id == RobotId::kBase ? p.base : p.explorer; };
  if (history_.empty() || t >= history_.back().utime) return truePose(id);
  if (t <= history_.front().utime) return pick(history_.front());
  auto hi = std::lower_bound(history_.begin(), history_.end(), t,
                             [](const PastPoses& p, int64_t u) { return p.utime < u; });
  auto lo = hi - 1;
  const double s = static_cast<double>(t - lo->utime) / static_cast<double>(hi->utime - lo->utime);
  const Pose2 a = pick(*lo), b = pick(*hi);
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y),
          a.theta + s * common::angleDiff(b.theta, a.theta)};
}

bool Simulation::command(RobotId id, const DriveCommand& cmd) {
  Robot& r = robot(id);
  if (!r.drive.setCommand(cmd)) {
    ++counters_.commands_rejected;
    return false;
  }
  ++counters_.commands_accepted;
  r.last_cmd_utime = utime_;
  r.has_cmd = true;
  return true;
}

void Simulation::stop(RobotId id) {
  robot(id).drive.stop();
  robot(id).has_cmd = false;
}

bool Simulation::due(double rate_hz) const {
  // Due when this step crossed a multiple of the period (exact in integer microseconds).
  const int64_t period = static_cast<int64_t>(std::llround(1e6 / rate_hz));
  const int64_t t = utime_ - options_.start_utime;
  return t / period != (t - step_us_) / period;
}

void Simulation::stepRobot(RobotId id, double dt) {
  Robot& r = robot(id);
  if (r.has_cmd &&
      utime_ - r.last_cmd_utime > static_cast<int64_t>(options_.command_timeout_s * 1e6)) {
    r.drive.stop();
    r.has_cmd = false;
    ++counters_.command_timeouts;
  }
  if (r.drive.command().v == 0.0 && r.drive.command().omega == 0.0 && r.drive.v() == 0.0 &&
      r.drive.omega() == 0.0) {
    return;  // at rest: no motion, no encoder noise
  }
  WheelTravel travel;
  double v = 0, w = 0;
  const Pose2 next = r.drive.propose(dt, &rng_drive_, &travel, &v, &w);
  const Pose2 other =
      robot(id == RobotId::kBase ? RobotId::kExplorer : RobotId::kBase).drive.pose();
  const double other_r =
      robot(id == RobotId::kBase ? RobotId::kExplorer : RobotId::kBase).spec.radius;
  const Eigen::Vector2d p = next.translation();
  bool blocked = (p - other.translation()).norm() < r.spec.radius + other_r &&
                 (p - other.translation()).norm() <
                     (r.drive.pose().translation() - other.translation()).norm();
  if (!blocked) {
    for (const auto& [a, b] : segments_) {
      if (pointSegmentDistance(p, a, b) < r.spec.radius &&
          pointSegmentDistance(p, a, b) <
              pointSegmentDistance(r.drive.pose().translation(), a, b)) {
        blocked = true;
        break;
      }
    }
  }
  if (blocked) {
    // The wheels stall against the obstacle: no motion and no encoder counts.
    r.drive.block();
    ++counters_.collisions[static_cast<int>(id)];
    return;
  }
  const Eigen::Vector2d from = r.drive.pose().translation();
  r.drive.commit(next, v, w);
  r.odom.step(travel, &rng_odom_);
  r.acc_left += r.odom.reading().d_left;
  r.acc_right += r.odom.reading().d_right;
  r.true_distance += (p - from).norm();
  for (const auto& h : world_.hazards) {
    if (segmentsIntersect(from, p, h.a, h.b)) {
      r.drive.jolt(h.heading_jolt);
      ++counters_.hazard_crossings;
    }
  }
}

StepEvents Simulation::step() {
  utime_ += step_us_;
  ++steps_;
  const double dt = 1e-6 * static_cast<double>(step_us_);
  stepRobot(RobotId::kBase, dt);
  stepRobot(RobotId::kExplorer, dt);
  recordPoses();
  StepEvents ev;
  ev.odom_due = due(options_.odom_rate_hz);
  ev.truth_due = due(options_.truth_rate_hz);
  ev.laser_due = due(world_.laser.rate_hz);
  return ev;
}

OdometrySample Simulation::takeOdometry(RobotId id) {
  Robot& r = robot(id);
  OdometrySample s;
  s.utime = utime_;
  s.pose = r.odom.reading().pose;
  s.d_left = r.acc_left;
  s.d_right = r.acc_right;
  s.distance = r.odom.reading().distance;
  const double dt = 1e-6 * static_cast<double>(utime_ - r.last_sample_utime);
  if (dt > 0) {
    s.v = 0.5 * (s.d_left + s.d_right) / dt;
    s.omega = (s.d_right - s.d_left) / r.odom.assumedWheelbase() / dt;
  }
  r.acc_left = r.acc_right = 0;
  r.last_sample_utime = utime_;
  return s;
}

int64_t Simulation::laserScanStartUtime() const {
  const LaserErrorParams& e = world_.laser.errors;
  if (!e.enabled || !e.scan_skew) return utime_;
  return utime_ - static_cast<int64_t>(std::llround(1e6 / world_.laser.rate_hz));
}

std::vector<float> Simulation::laserScan() {
  ++counters_.scans;
  // Beam 0 at the scan's start, the last beam now.
  const int64_t t0 = laserScanStartUtime();
  ScanMotion m;
  m.sensor_start = truePoseAt(RobotId::kBase, t0);
  m.sensor_end = truePose(RobotId::kBase);
  m.targets_start = {truePoseAt(RobotId::kExplorer, t0)};
  m.targets_end = {truePose(RobotId::kExplorer)};
  return simulateLaserScan(world_, m, world_.laser, &rng_laser_);
}

Pose2 Simulation::baseCameraPose() const {
  return truePose(RobotId::kBase).compose(Pose2(0, 0, pan_));
}

cv::Mat Simulation::render(const Pose2& camera, const CameraModel& model, RobotId viewer,
                           std::vector<uint8_t>* jpeg) {
  if (jpeg) jpeg->clear();
  std::vector<RobotBody> bodies;
  for (RobotId id : {RobotId::kBase, RobotId::kExplorer}) {
    if (id == viewer) continue;
    RobotBody b = robotBody(robot(id).spec, truePose(id), id == RobotId::kExplorer);
    b.three_plane_target = id == RobotId::kExplorer && world_.camera_sees_fins;
    bodies.push_back(b);
  }
  RenderEffects fx = jitteredEffects(options_.gain_jitter, options_.offset_jitter,
                                     options_.image_noise, rng_camera_);
  // Rotation smears the image sideways by the angle turned during the exposure.
  const double omega = robot(viewer).drive.omega();
  fx.blur_px = std::abs(omega) * options_.exposure_s * model.intrinsics().fx;
  fx.yaw_rate = omega;
  fx.time_s = time();
  ++counters_.images;
  const cv::Mat sensor = renderSensorImage(world_, camera, model, bodies, fx, &rng_camera_);
  if (model.errors.jpeg_quality <= 0) return sensor;
  // The camera compresses: the image is what a subscriber decodes from the bytes it sends.
  std::vector<uint8_t> bytes = encodeJpeg(sensor, model.errors.jpeg_quality);
  cv::Mat delivered = cv::imdecode(bytes, cv::IMREAD_GRAYSCALE);
  if (jpeg) *jpeg = std::move(bytes);
  return delivered;
}

cv::Mat Simulation::renderExplorerCamera(std::vector<uint8_t>* jpeg) {
  return render(truePose(RobotId::kExplorer), world_.explorer_camera, RobotId::kExplorer, jpeg);
}

cv::Mat Simulation::renderBaseCamera(std::vector<uint8_t>* jpeg) {
  return render(baseCameraPose(), world_.base_camera, RobotId::kBase, jpeg);
}

}  // namespace tether::sim
