#pragma once
// The simulated hardware without any middleware: two differential-drive bodies with
// odometry, the base's laser and the two cameras, stepped at a fixed physics rate in
// simulation time. tether-sim wraps it with LCM; tests and benches drive it directly.
// Every random stream derives from the seed, so a run with the same seed and the same
// commands at the same simulation times is identical.

#include <array>
#include <cstdint>
#include <deque>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "common/pose2.h"
#include "sim/camera_renderer.h"
#include "sim/diff_drive.h"
#include "sim/laser_model.h"
#include "sim/odometry_model.h"
#include "sim/world.h"

namespace tether::sim {

enum class RobotId { kBase = 0, kExplorer = 1 };
const char* robotName(RobotId id);  // "base", "explorer"

struct SimulationOptions {
  uint64_t seed = 1;
  double physics_rate_hz = 100.0;
  double odom_rate_hz = 50.0;
  double truth_rate_hz = 50.0;
  double command_timeout_s = 0.5;  // a robot stops when no command came for this long
  int64_t start_utime = 1000000;   // us: the fixed epoch of simulation time
  int64_t resume_utime = 0;        // us: a resumed world's clock starts here (0: at the epoch)
  double exposure_s = 0.03;        // for motion blur
  double gain_jitter = 0.08;       // per-image gain ~ 1 + N(0, gain_jitter²)
  double offset_jitter = 6.0;      // grey levels, per-image offset ~ N(0, offset_jitter²)
  double image_noise = 2.0;        // grey levels, per-pixel sensor noise
};

// Odometry as a wheel base reports it: pose plus the wheel travels since the previous sample.
struct OdometrySample {
  int64_t utime = 0;
  common::Pose2 pose;
  double d_left = 0, d_right = 0;  // m since the previous sample
  double v = 0, omega = 0;         // measured over the interval
  double distance = 0;             // m, total by odometry
};

struct StepEvents {
  bool odom_due = false, truth_due = false, laser_due = false;
};

struct SimulationCounters {
  int64_t commands_accepted = 0, commands_rejected = 0, command_timeouts = 0;
  std::array<int64_t, 2> collisions{0, 0};  // steps blocked, per robot
  int64_t hazard_crossings = 0;
  int64_t scans = 0, images = 0;
};

class Simulation {
 public:
  Simulation(World world, const SimulationOptions& options = {});

  int64_t utime() const { return utime_; }
  double time() const { return 1e-6 * static_cast<double>(utime_ - options_.start_utime); }
  const World& world() const { return world_; }
  const SimulationOptions& options() const { return options_; }

  // A velocity command received now; false (and counted) if NaN or absurd.
  bool command(RobotId id, const DriveCommand& cmd);
  void stop(RobotId id);
  void setPan(double pan) { pan_ = pan; }
  double pan() const { return pan_; }

  // Advances one physics step (1 / physics_rate_hz) and says which outputs fell due.
  StepEvents step();

  const common::Pose2& truePose(RobotId id) const { return robot(id).drive.pose(); }
  // The true pose at an earlier simulation time of the last seconds (interpolated between
  // physics steps; held at the oldest pose kept, or the current one for later times).
  common::Pose2 truePoseAt(RobotId id, int64_t utime) const;
  // The odometry since the previous call for this robot.
  OdometrySample takeOdometry(RobotId id);
  const OdometryReading& odometry(RobotId id) const { return robot(id).odom.reading(); }
  double trueDistance(RobotId id) const { return robot(id).true_distance; }

  // The base laser scan that ends now (noise from the laser stream). With the realistic
  // profile's scan skew its beams were taken in turn since laserScanStartUtime().
  std::vector<float> laserScan();
  // When beam 0 of the scan that ends now was taken.
  int64_t laserScanStartUtime() const;
  // Camera images now: the explorer's forward camera, and the base camera at the current pan,
  // as a subscriber receives them. A camera that compresses (errors.jpeg_quality) returns the
  // decoded image and, when `jpeg` is given, the bytes it sent; otherwise `jpeg` is cleared.
  cv::Mat renderExplorerCamera(std::vector<uint8_t>* jpeg = nullptr);
  cv::Mat renderBaseCamera(std::vector<uint8_t>* jpeg = nullptr);
  common::Pose2 baseCameraPose() const;

  const SimulationCounters& counters() const { return counters_; }

 private:
  struct Robot {
    Robot(const RobotSpec& s, const common::Pose2& start)
        : spec(s), drive(s.drive, start), odom(s.odometry, s.drive.wheelbase, start) {}
    RobotSpec spec;
    DiffDrive drive;
    OdometryModel odom;
    int64_t last_cmd_utime = 0;
    bool has_cmd = false;
    double acc_left = 0, acc_right = 0;
    int64_t last_sample_utime = 0;
    double true_distance = 0;
  };
  Robot& robot(RobotId id) { return robots_[static_cast<int>(id)]; }
  const Robot& robot(RobotId id) const { return robots_[static_cast<int>(id)]; }
  void stepRobot(RobotId id, double dt);
  cv::Mat render(const common::Pose2& camera, const CameraModel& model, RobotId viewer,
                 std::vector<uint8_t>* jpeg);
  bool due(double rate_hz) const;

  struct PastPoses {
    int64_t utime;
    common::Pose2 base, explorer;
  };
  void recordPoses();

  World world_;
  SimulationOptions options_;
  std::deque<PastPoses> history_;  // true poses of the last seconds, oldest first
  std::vector<Segment> segments_;
  std::vector<Robot> robots_;
  int64_t utime_;
  int64_t step_us_;
  int64_t steps_ = 0;
  double pan_ = 0.0;
  std::mt19937_64 rng_drive_, rng_odom_, rng_laser_, rng_camera_;
  SimulationCounters counters_;
};

}  // namespace tether::sim
