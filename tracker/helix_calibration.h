#pragma once
// The helix tracker's calibration (paper 1.4.2, footnote 1): a look-up table relating the image
// row of the stripe pattern to the distance of the observed robot, built from images taken at
// known distances with one camera (tether-calibrate-helix renders them in the simulator).
//
// For each distance the table holds what the tracker measures of the pattern there (see
// HelixPatternMeasurement): the pattern's row below the principal point and its span, both
// corrected to the optical axis (a level camera sees a column at angle ψ with depths shorter by
// cos ψ, so row offsets are multiplied by cos ψ), and the RMS residuals of ρ, φ and θ found by
// running the tracker on validation images near that distance (they give the covariance).
// The camera height above the floor is estimated from the same images (row / span ratio).
//
// A real camera is neither an ideal pinhole nor level on its mount: the table then also holds
// the camera's lens (intrinsics and distortion of its tether-calibrate-camera file) and the
// mount's yaw, pitch and roll that tether-calibrate-helix estimated, and the tracker resamples
// every image into the level nominal pinhole camera (`camera`) before measuring. Row and span
// are in that level view. `tilt_sigma_deg` is how much the camera tilts from image to image
// (the robot rocking on its floor), seen in the rows: it weights the row against the span.
//
// File (YAML, versioned; load() rejects anything else with the file, key and value):
//   format: tether_helix_calibration
//   version: 2                         # 1: no lens, mount or tilt_sigma_deg (a level pinhole)
//   camera: {width: 640, height: 480, fx: .., fy: .., cx: .., cy: ..}
//   lens: {fx: .., fy: .., cx: .., cy: .., k1: .., k2: .., p1: .., p2: .., k3: .., source: ..}
//   mount: {yaw_deg: .., pitch_deg: .., roll_deg: ..}   # optional, like lens
//   tilt_sigma_deg: 0.9                                 # optional, default 0
//   camera_forward_m: 0.02                              # optional, default 0
//   camera_height_m: 0.5
//   entries:              # ascending distance; row_px and span_px strictly decreasing
//     - {distance_m: 1.0, row_px: 59.1, span_px: 114.2, sigma_rho_m: .., sigma_phi_rad: ..,
//        sigma_theta_rad: .., samples: 12}

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "common/camera_intrinsics.h"

namespace tether::tracker {

// Pinhole intrinsics of the image the tracker is given.
using common::CameraIntrinsics;

// How the camera sits on the base, in the base's frame (x forward, y left, z up), rad: the
// optical axis turned left (yaw), up (pitch) and the image turned with its left side up (roll),
// as the simulator's mount_error.
struct HelixMount {
  double yaw = 0.0, pitch = 0.0, roll = 0.0;
};

struct HelixCalibrationEntry {
  double distance = 0.0;     // m, ρ: camera (pan axis) to the target's axis
  double row_px = 0.0;       // px, pattern row below the principal point, axis-corrected
  double span_px = 0.0;      // px, pattern span (top to bottom stripe edge), axis-corrected
  double sigma_rho = 0.0;    // m, RMS of ρ on validation images near this distance
  double sigma_phi = 0.0;    // rad
  double sigma_theta = 0.0;  // rad
  int samples = 0;           // calibration images averaged
};

// One image's raw measurement at a known distance, for building the table.
struct HelixCalibrationSample {
  double distance = 0.0;  // m, the truth
  double row_px = 0.0;    // px, as HelixPatternMeasurement
  double span_px = 0.0;   // px
};

class HelixCalibration {
 public:
  static constexpr const char* kFormat = "tether_helix_calibration";
  static constexpr int kVersion = 2;

  int width = 0, height = 0;    // px, image size it was made for
  CameraIntrinsics intrinsics;  // of the images given to the tracker (the driver's nominal)
  // The camera's own calibration (tether-calibrate-camera); none: images are ideal pinholes.
  std::optional<common::CameraCalibration> lens;
  HelixMount mount;         // estimated by tether-calibrate-helix (zero: level)
  double tilt_sigma = 0.0;  // rad, RMS tilt from image to image (rocking)
  // m, the camera's optical centre ahead of the pan axis (mount and floor): the table's
  // distances are the pan axis', the pattern's geometry is seen from the camera.
  double camera_forward = 0.0;
  double camera_height = 0.0;  // m, optical centre above the floor (estimated)
  std::vector<HelixCalibrationEntry> entries;

  // Builds the table from samples: groups them by distance (equal distances within 1 mm),
  // averages each group and estimates the camera height from row/span of all samples
  // (pattern_mean_height and pattern_span_m are the target's, see HelixTracker).
  // With rows_from_span each entry's row is the one a level camera at that height sees with
  // the entry's span: for a camera that tilts from image to image, whose averaged rows scatter
  // by more than the table's steps; the table is then not validated (the caller smooths the
  // spans first). Throws std::invalid_argument if fewer than two distances remain or the table
  // is not monotonic. The sigmas are left 0 (the validation fills them).
  static HelixCalibration fromSamples(const std::vector<HelixCalibrationSample>& samples, int width,
                                      int height, const CameraIntrinsics& k,
                                      double pattern_mean_height, double pattern_span_m,
                                      bool rows_from_span = false);

  // Distance for a measured row offset (interpolated linearly in 1/row, which is how the row
  // of a fixed height varies with depth); nullopt outside the table. `slope` gets dρ/drow.
  std::optional<double> distanceFromRow(double row_px, double* slope = nullptr) const;
  // The same for the pattern span (used to cross-check the row).
  std::optional<double> distanceFromSpan(double span_px, double* slope = nullptr) const;
  // The entry's fields interpolated at distance rho (clamped to the table's ends).
  HelixCalibrationEntry at(double rho) const;
  // Whether images must be resampled into the level pinhole view before measuring.
  bool needsLevelling() const {
    return lens.has_value() || mount.yaw != 0.0 || mount.pitch != 0.0 || mount.roll != 0.0;
  }
  double minDistance() const { return entries.empty() ? 0.0 : entries.front().distance; }
  double maxDistance() const { return entries.empty() ? 0.0 : entries.back().distance; }

  // Throws std::invalid_argument naming `source` and the first problem (sizes, intrinsics,
  // fewer than 2 entries, distances not ascending, rows or spans not strictly decreasing,
  // negative sigmas).
  void validate(const std::string& source) const;

  std::string toYaml() const;
  // Throws common::ParamError naming the source, key and value (wrong format name or version,
  // unknown or missing keys, bad values), then validate()'s errors as ParamError too.
  static HelixCalibration fromYaml(const std::string& text, const std::string& source);
  void save(const std::string& path) const;  // throws std::runtime_error if it cannot write
  static HelixCalibration load(const std::string& path);
  // The tables shipped with the sources for the simulator's base camera: the ideal profile's
  // level pinhole (tracker/helix_calibration.yaml, the default) and the realistic profile's
  // camera, calibrated as a user does (tracker/helix_calibration_realistic.yaml).
  static std::string defaultPath();
  static std::string realisticPath();
};

}  // namespace tether::tracker
