#pragma once
// Wheel-encoder odometry with the error sources of a real base (Borenstein's classification):
//  - systematic: each wheel's encoder scale differs from the nominal one (unequal wheel radii)
//    and the wheelbase the robot assumes differs from the true one;
//  - non-systematic: Gaussian noise on each wheel's travel growing with the distance rolled,
//    extra heading noise growing with the angle turned, and occasional slips (a sudden heading
//    error) at a rate per metre.
// The pose integrates the measured wheel travels with the assumed wheelbase. It starts at the
// robot's true start pose (the odometry frame coincides with the world frame at t = 0) and is
// never corrected.

#include <random>

#include "common/pose2.h"
#include "sim/diff_drive.h"

namespace tether::sim {

struct OdometryErrorParams {
  double left_scale = 1.0008;      // measured / true travel of the left wheel
  double right_scale = 0.9995;     // measured / true travel of the right wheel
  double wheelbase_scale = 1.006;  // assumed / true wheelbase
  double sigma_wheel = 0.004;      // m per sqrt(m) of travel, per wheel
  double sigma_turn = 0.012;       // rad per sqrt(rad) turned, on the heading
  double slip_rate = 0.02;         // slips per metre travelled
  double slip_sigma = 0.01;        // rad, heading error of one slip
};

struct OdometryReading {
  common::Pose2 pose;     // odometry frame
  double d_left = 0.0;    // m, measured left travel of the step
  double d_right = 0.0;   // m
  double distance = 0.0;  // m, total path length by odometry
  int slips = 0;          // slips so far (for diagnostics)
};

class OdometryModel {
 public:
  OdometryModel(const OdometryErrorParams& errors, double true_wheelbase,
                const common::Pose2& start);
  // Feeds the true wheel travels of one step; rng null: only the systematic errors.
  void step(const WheelTravel& truth, std::mt19937_64* rng);
  const OdometryReading& reading() const { return reading_; }
  double assumedWheelbase() const { return wheelbase_; }

 private:
  OdometryErrorParams e_;
  double wheelbase_;  // assumed
  OdometryReading reading_;
};

}  // namespace tether::sim
