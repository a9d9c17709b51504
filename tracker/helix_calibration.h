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
// File (YAML, versioned; load() rejects anything else with the file, key and value):
//   format: tether_helix_calibration
//   version: 1
//   camera: {width: 640, height: 480, fx: .., fy: .., cx: .., cy: ..}
//   camera_height_m: 0.5
//   entries:              # ascending distance; row_px and span_px strictly decreasing
//     - {distance_m: 1.0, row_px: 59.1, span_px: 114.2, sigma_rho_m: .., sigma_phi_rad: ..,
//        sigma_theta_rad: .., samples: 12}

#include <optional>
#include <string>
#include <vector>

#include "common/camera_intrinsics.h"

namespace tether::tracker {

// Pinhole intrinsics of the image the tracker is given.
using common::CameraIntrinsics;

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
  static constexpr int kVersion = 1;

  int width = 0, height = 0;  // px, image size it was made for
  CameraIntrinsics intrinsics;
  double camera_height = 0.0;  // m, optical centre above the floor (estimated)
  std::vector<HelixCalibrationEntry> entries;

  // Builds the table from samples: groups them by distance (equal distances within 1 mm),
  // averages each group and estimates the camera height from row/span of all samples
  // (pattern_mean_height and pattern_span_m are the target's, see HelixTracker).
  // Throws std::invalid_argument if fewer than two distances remain or the table is not
  // monotonic. The sigmas are left 0 (setValidation fills them).
  static HelixCalibration fromSamples(const std::vector<HelixCalibrationSample>& samples, int width,
                                      int height, const CameraIntrinsics& k,
                                      double pattern_mean_height, double pattern_span_m);

  // Distance for a measured row offset (interpolated linearly in 1/row, which is how the row
  // of a fixed height varies with depth); nullopt outside the table. `slope` gets dρ/drow.
  std::optional<double> distanceFromRow(double row_px, double* slope = nullptr) const;
  // The same for the pattern span (used to cross-check the row).
  std::optional<double> distanceFromSpan(double span_px, double* slope = nullptr) const;
  // The entry's fields interpolated at distance rho (clamped to the table's ends).
  HelixCalibrationEntry at(double rho) const;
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
  // The table shipped with the sources (tracker/helix_calibration.yaml).
  static std::string defaultPath();
};

}  // namespace tether::tracker
