#pragma once
// How a base camera sits on its mount (yaw, pitch, roll) and its height, from the helix
// target seen at known places: the part of tether-calibrate-helix that calibrates the mounted
// camera (the lens is the camera calibration's, tether-calibrate-camera).
//
// Each observation is the stripe pattern measured (HelixTracker::measurePattern) in the image
// undistorted with the lens but not rotated, with the explorer's true distance and bearing from
// the pan direction. The pattern's centre (at the stripes' mean edge height, on the cylinder's
// front) and the slope of its rows across the columns are predicted through the mount's
// rotation; Gauss-Newton fits the rotation and the height to all of them. The principal point's
// error of the lens calibration is indistinguishable from a turn of the mount and is absorbed
// into it (cx into yaw, cy into pitch), which is what the tracker needs.

#include <vector>

#include "common/camera_intrinsics.h"
#include "tracker/helix_calibration.h"

namespace tether::tracker {

struct HelixMountObservation {
  double distance = 0.0;          // m, true ρ to the cylinder's axis
  double bearing = 0.0;           // rad, true bearing of the axis from the pan direction (CCW)
  double measured_bearing = 0.0;  // rad, HelixPatternMeasurement::bearing
  double row_px = 0.0;            // px, HelixPatternMeasurement::row_px
  double row_slope = 0.0;         // px / px, HelixPatternMeasurement::row_slope
};

struct HelixMountFit {
  HelixMount mount;
  double camera_height = 0.0;  // m
  double rms_row_rad = 0.0;    // RMS of the centre's vertical residual (tilt from image to image)
  double rms_slope_rad = 0.0;  // RMS of the rows' slope residual (roll from image to image)
  int observations = 0;
};

// Depth of the cylinder's surface the central columns of the pattern see, on average (the
// measurement averages the central `central_fraction` of the silhouette's width).
double helixCentralDepth(double distance, double radius, double central_fraction);

// Throws std::invalid_argument with fewer than 8 observations or a fit that does not converge.
// mean_height: the stripes' mean edge height (HelixTracker::edgeMeanHeight); initial_height: a
// first guess of the camera height (its nominal mount).
HelixMountFit fitHelixMount(const std::vector<HelixMountObservation>& obs,
                            const common::CameraIntrinsics& k, double mean_height, double radius,
                            double central_fraction, double initial_height);

}  // namespace tether::tracker
