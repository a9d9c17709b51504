#pragma once
// Geometry of the two tracking targets the explorer carries (paper 1.4.2, 1.4.3). The simulator
// draws them and the trackers fit them, so both read the one definition here. Coordinates are
// in the explorer's body frame (x forward, y left, z up from the floor), metres and radians.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "common/angle.h"
#include "common/pose2.h"

namespace tether::common {

// Three vertical fins from a common centre (the robot's centre). Consecutive fins are 100°,
// 120° and 140° apart, so every pair of adjacent fins meets at a different angle: seeing any
// two adjacent fins tells which side of the robot faces the laser.
struct ThreePlaneTarget {
  double fin_length = 0.25;  // m, from the centre outwards
  double height = 0.30;      // m, fin height
  double bottom = 0.20;      // m, height of the fins' lower edge above the floor
  // Fin directions in the body frame: 0°, 100°, 220° (then 140° back to the first).
  std::array<double, 3> fin_angles{0.0, deg2rad(100.0), deg2rad(220.0)};

  // The angle swept from fin i to fin i+1 (counter-clockwise), i in 0..2.
  double gapAfter(int i) const {
    const double g = wrapAngle(fin_angles[(i + 1) % 3] - fin_angles[i]);
    return g < 0 ? g + 2 * kPi : g;
  }
  // End point of fin i in the frame of `pose` (the centre is pose's origin).
  Eigen::Vector2d finTip(const Pose2& pose, int i) const {
    return pose.transformPoint(
        {fin_length * std::cos(fin_angles[i]), fin_length * std::sin(fin_angles[i])});
  }
  // Height range a horizontal laser must lie in to see the fins.
  double midHeight() const { return bottom + 0.5 * height; }
};

// The helix target (paper Fig. 1.3a): a vertical cylinder with, at the bottom, dark horizontal
// stripes whose spacings have distinctive ratios (they identify the robot), and above them a
// dark band wound once around the cylinder as a helix. Its height at the azimuth facing the
// camera tells the relative heading.
struct HelixTarget {
  double radius = 0.12;  // m
  // Dark stripes (z bottom, z top), bottom to top. Gaps 3 : 5 : 2 cm make the ratio signature.
  std::vector<std::array<double, 2>> stripes{
      {0.30, 0.32}, {0.35, 0.37}, {0.42, 0.44}, {0.46, 0.48}};
  double helix_bottom = 0.52;  // m, centre line of the band at azimuth 0 (body +x)
  double helix_top = 0.82;     // m, centre line of the band after one turn (azimuth 2π⁻)
  double helix_band = 0.03;    // m, vertical width of the band
  double top = 0.86;           // m, top of the cylinder

  // Height of the helix centre line at body azimuth a (0 at +x, counter-clockwise).
  double helixHeightAt(double azimuth) const {
    double a = std::fmod(azimuth, 2 * kPi);
    if (a < 0) a += 2 * kPi;
    return helix_bottom + (helix_top - helix_bottom) * a / (2 * kPi);
  }
  // Inverse: body azimuth whose helix height is z (z within the helix's span).
  double azimuthAtHeight(double z) const {
    return 2 * kPi * (z - helix_bottom) / (helix_top - helix_bottom);
  }
  double patternBottom() const { return stripes.front()[0]; }
};

}  // namespace tether::common
