#include "experiments/experiment_odometry_tour.h"

#include <cmath>
#include <random>

#include "common/angle.h"
#include "sim/odometry_model.h"

namespace tether::experiments {

std::vector<common::Pose2> odometryTour(const std::vector<common::Pose2>& truth,
                                        const common::Pose2& start, const sim::RobotSpec& robot,
                                        uint64_t seed) {
  std::vector<common::Pose2> out;
  if (truth.empty()) return out;
  std::mt19937_64 rng(seed);
  const double b = robot.drive.wheelbase;
  // The odometry frame is the world frame moved so that the first true pose reads `start`.
  const common::Pose2 anchor = start.compose(truth.front().inverse());
  sim::OdometryModel odo(robot.odometry, b, truth.front());
  auto turn = [&](double dtheta) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(dtheta) / 0.02)));
    for (int i = 0; i < n; ++i) {
      const double d = dtheta / n * 0.5 * b;
      odo.step({-d, d}, &rng);
    }
  };
  auto drive = [&](double dist) {
    const int n = std::max(1, static_cast<int>(std::ceil(dist / 0.01)));
    for (int i = 0; i < n; ++i) odo.step({dist / n, dist / n}, &rng);
  };
  out.push_back(anchor.compose(odo.reading().pose));
  for (size_t i = 1; i < truth.size(); ++i) {
    const common::Pose2& a = truth[i - 1];
    const common::Pose2& c = truth[i];
    const Eigen::Vector2d d = c.translation() - a.translation();
    const double dist = d.norm();
    double heading = a.theta;
    if (dist > 1e-6) {
      const double dir = std::atan2(d.y(), d.x());
      turn(common::angleDiff(dir, heading));
      drive(dist);
      heading = dir;
    }
    turn(common::angleDiff(c.theta, heading));
    out.push_back(anchor.compose(odo.reading().pose));
  }
  return out;
}

}  // namespace tether::experiments
