#pragma once
// Pairs property readings with the explorer's pose at their time. Only readings taken while the
// explorer stands still are kept (at a stop its tethered pose is at its best, and a reading
// during motion mixes places); the readings of one stop become one sample: their mean value,
// the sensor's sigma over sqrt(n), and the stop's pose covariance, which does not shrink with n
// because every reading of the stop shares the same pose error.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "property/gp_field.h"

namespace tether::property {

// One EXPLORER_POSE message, in plain types.
struct PoseRecord {
  int64_t utime = 0;  // us
  Eigen::Vector2d fused = Eigen::Vector2d::Zero();
  Eigen::Matrix2d fused_cov = Eigen::Matrix2d::Zero();  // position block, m^2
  Eigen::Vector2d odometry = Eigen::Vector2d::Zero();   // odometry alone, world frame
};

struct PropertyReading {
  int64_t utime = 0;
  double value = 0.0, sigma = 0.0;
};

// Which pose a reading is placed at: the fused (tethered) one with its covariance, or odometry
// alone, taken as exact (the message carries no odometry covariance).
enum class PoseSource { kFused, kOdometry };

struct PairingOptions {
  double max_speed = 0.02;    // m/s over the window: faster is moving
  double window_s = 0.5;      // s either side of the reading over which speed is measured
  double stop_radius = 0.02;  // m: consecutive still readings this close form one stop
};

struct Pairing {
  std::vector<FieldSample> samples;  // one a stop
  int still = 0;                     // readings taken standing still (in the samples)
  int moving = 0;                    // left out
  int unpaired = 0;                  // no pose either side of the reading
};

// `poses` sorted by time; `readings` in any order. Stillness is judged on the fused poses for
// both sources, so that both maps are made from the same readings.
Pairing pairReadings(const std::vector<PoseRecord>& poses,
                     const std::vector<PropertyReading>& readings, PoseSource source,
                     const PairingOptions& options = {});

}  // namespace tether::property
