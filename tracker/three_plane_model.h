#pragma once
// The three-plane target as a laser sees it: rays from the sensor origin against the three
// fins (zero-thickness vertical planes, so 2-D segments), nearest hit first. Used both to
// predict what a scan of a target at a given pose looks like and as the measurement model of
// the rigid fit (range residuals with their Jacobian with respect to the target pose).

#include <Eigen/Core>
#include <array>
#include <optional>

#include "common/pose2.h"
#include "common/target_geometry.h"

namespace tether::tracker {

struct FinHit {
  double range = 0.0;          // m along the beam
  int fin = -1;                // 0..2
  double s = 0.0;              // m from the target centre along the fin
  double incidence_cos = 0.0;  // |cos| of the angle between the beam and the fin's normal
};

// A target pose with its fin directions worked out, for casting many beams at one pose.
struct PosedTarget {
  Eigen::Vector2d centre;
  std::array<Eigen::Vector2d, 3> u;   // unit fin directions
  std::array<Eigen::Vector2d, 3> up;  // u rotated by +90° (d u / d θ)
};

class ThreePlaneModel {
 public:
  explicit ThreePlaneModel(const common::ThreePlaneTarget& target = {});
  const common::ThreePlaneTarget& target() const { return target_; }

  // Nearest fin hit by the beam at `beam_angle` from the sensor origin, for a target at `pose`
  // (sensor frame); none when the beam misses every fin.
  std::optional<FinHit> rayCast(const common::Pose2& pose, double beam_angle) const;
  PosedTarget posed(const common::Pose2& pose) const;
  // The same with a precomputed pose and the beam's unit direction b.
  std::optional<FinHit> rayCast(const PosedTarget& t, const Eigen::Vector2d& b) const;
  Eigen::RowVector3d rangeJacobian(const PosedTarget& t, const Eigen::Vector2d& b, int fin) const;
  double distanceToFins(const PosedTarget& t, const Eigen::Vector2d& p) const;
  // d range / d (x, y, θ) of the hit of that beam on fin `fin` (its infinite line).
  Eigen::RowVector3d rangeJacobian(const common::Pose2& pose, double beam_angle, int fin) const;
  // Distance from a sensor-frame point to the nearest fin segment.
  double distanceToFins(const common::Pose2& pose, const Eigen::Vector2d& p) const;
  // Angular radius (rad) of the target seen from the origin at distance rho, with a margin (m).
  double angularRadius(double rho, double margin = 0.0) const;

 private:
  common::ThreePlaneTarget target_;
};

}  // namespace tether::tracker
