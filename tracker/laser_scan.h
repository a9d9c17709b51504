#pragma once
// A planar range scan in the sensor frame, independent of any driver or message type: one range
// and one beam angle per beam, so scanners of any angular resolution (the simulator's 4096
// beams over 360°, CARMEN logs' 180-361 beams over 180°) are handled alike.

#include <Eigen/Core>
#include <vector>

namespace tether::tracker {

struct LaserScan {
 public:
  std::vector<float> ranges;   // m; 0 (or anything outside [range_min, range_max]) = no return
  std::vector<double> angles;  // rad, sensor frame (CCW, 0 = forward), strictly increasing
  double range_min = 0.0;      // m
  double range_max = 1e9;      // m
  // Unit beam directions (cos, sin of angles), filled by uniform() or prepare(); the trackers
  // prepare a copy themselves when it is missing.
  std::vector<Eigen::Vector2d> dirs;

  // Beam i at angle_min + i * increment. Throws std::invalid_argument unless increment > 0.
  static LaserScan uniform(std::vector<float> ranges, double angle_min, double increment,
                           double range_min, double range_max);

  int size() const { return static_cast<int>(ranges.size()); }
  bool valid(int i) const {
    const float r = ranges[i];
    return r > 0.0f && r >= range_min && r <= range_max;
  }
  Eigen::Vector2d point(int i) const {
    return prepared() ? Eigen::Vector2d(ranges[i] * dirs[i]) : pointSlow(i);
  }
  const Eigen::Vector2d& direction(int i) const { return dirs[i]; }
  bool prepared() const { return dirs.size() == angles.size(); }
  void prepare();
  // True when the beams cover the full circle, so that the last beam neighbours the first.
  bool fullCircle() const;
  // Throws std::invalid_argument when sizes differ, an angle is not finite or angles do not
  // increase strictly.
  void check() const;
  // Index of the first beam whose angle is >= a (size() if none); a is not wrapped.
  int lowerBound(double a) const;

 private:
  Eigen::Vector2d pointSlow(int i) const;
};

}  // namespace tether::tracker
