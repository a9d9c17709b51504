#pragma once
// The helix visual tracker (paper 1.4.2): finds the explorer's striped cylinder
// (common::HelixTarget) in one base-camera image and returns [ρ φ θ] with covariance.
//
// 1. Columns. Each image column is classified dark / light against a local threshold (the
//    midpoint of the vertical running min and max, where they differ by min_contrast), and its
//    dark runs are found with sub-pixel edges. A column crosses the stripe pattern where four
//    consecutive dark runs have edges at the stripes' heights up to one affine map (row = p - s z
//    along one column of a level camera): the 3 : 5 : 2 gaps and the equal stripe widths are
//    the signature, checked by the residual of that fit. The bottom stripe's lower edge is not
//    used (the robot's body just below it can merge with it).
// 2. Patterns. Adjacent matching columns at consistent rows and scale form one candidate; its
//    width in pixels against the stripe scale is the length-to-width test (the stripes span the
//    cylinder, 2 r, while each is 2 cm thick). The silhouette's left and right ends give the
//    bearing: φ = pan + mean of their angles (a cylinder's silhouette is symmetric about the
//    direction of its axis).
// 0. Levelling. With a calibration that holds the camera's lens and mount (HelixLevelling), the
//    image is first resampled into the level nominal pinhole view; the steps below assume one.
// 3. Distance. The pattern's span (its scale) maps to ρ through the calibration table
//    (HelixCalibration); so does its row (the mean edge row of the central columns): times
//    cos ψ of each column (a level camera's depth along column angle ψ). The row moves with
//    every tilt of the camera (1 deg is 10 px, as much as the row itself at 4.5 m), the span
//    hardly: the two are averaged with weights from pixel noise and the calibration's tilt from
//    image to image, and must agree within both (a striped thing of the right ratios at the
//    wrong height for its size is not the target).
// 4. Heading. In each central column the helix band (one dark run of the band's thickness
//    above the stripes) gives its height relative to the column's own stripes:
//    z = z̄ + (v̄ - v) t / fy, v̄ the column's mean edge row at mean edge height z̄ and t the
//    column's depth on the cylinder of radius r at distance ρ (a tilt moves band and stripes
//    alike); the band's height is the body azimuth a at that point
//    (HelixTarget::azimuthAtHeight), and subtracting the column's azimuth offset β from the
//    point facing the camera gives the body azimuth a_f of the direction to the camera
//    (circular mean over the columns, so the helix's seam at a = 0 is harmless). The camera
//    sits at φ + π seen from the explorer, in the base frame; in the explorer's body frame that
//    is a_f, so the relative heading is θ = φ + π − a_f.
// 5. Covariance: the calibration's validation RMS of ρ, φ, θ at that distance, floored by
//    pixel-noise propagation; cov(φ, θ) = σφ² because θ contains φ.
// No detection rather than a wrong one: any failed check, or two acceptable candidates, gives
// no detection with the reason.
//
// Frames: the camera's optical centre is on the pan axis at the base's origin; pan is the
// optical axis' angle in the base frame (counter-clockwise). Image: 8-bit grey, of the camera
// the calibration was made with; after levelling, level up to the rocking of the floor.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/angle.h"
#include "common/param_reader.h"
#include "common/target_geometry.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_levelling.h"
#include "tracker/tracker_detection.h"

namespace tether::tracker {

struct HelixTrackerParams {
  common::HelixTarget target;
  int threshold_half_window = 24;       // px, rows above and below for the local min / max
  double min_contrast = 40.0;           // grey levels between local max and min
  double max_edge_residual = 0.8;       // px, of each stripe edge from the column's affine fit
  double min_stripe_px = 1.0;           // px, thinnest stripe (sets the far limit)
  int min_columns = 5;                  // matching columns in one pattern
  double max_row_jump = 1.5;            // px, between adjacent columns of one pattern
  double max_scale_jump = 0.15;         // relative, between adjacent columns of one pattern
  double min_width_ratio = 0.7;         // pattern width / (2 r · scale), lower bound
  double max_width_ratio = 1.2;         // upper bound
  double central_fraction = 0.5;        // of the pattern width, used for row and helix
  double max_span_disagreement = 0.08;  // relative, row vs the span's row (beyond 3 σ and 1 px)
  double helix_band_tolerance = 0.45;   // relative thickness error of the helix band (+ 1 px)
  int min_helix_columns = 3;
  double max_helix_spread = common::deg2rad(25.0);    // rad, of a column's a_f from the mean
  double max_azimuth_offset = common::deg2rad(55.0);  // rad, |β| of columns used for the helix
  // rad: the largest tilt of the levelled camera from level (rocking, calibration error); the
  // stripes are searched from this far above the horizon row down.
  double max_tilt = common::deg2rad(4.0);

  // Reads the keys of a YAML mapping (same names as the fields; target is not read).
  void read(common::ParamReader& r);
};

// What the tracker measures of the stripe pattern before the table is applied (also what the
// calibration records at known distances).
struct HelixPatternMeasurement {
  double row_px = 0.0;   // px, axis-corrected mean edge row below cy (central columns)
  double span_px = 0.0;  // px, axis-corrected span between the outer used edges
  double u_left = 0.0, u_right = 0.0;  // px, silhouette ends (column edges)
  double bearing = 0.0;                // rad, of the cylinder's axis from the optical axis (CCW)
  int columns = 0;                     // matching columns
  int width_px = 0;                    // u_right - u_left
  double fit_rms = 0.0;                // px, RMS of the column fits
  double row_slope = 0.0;  // px / px, of the columns' mean edge row against the column (roll)
};

// A candidate pattern with the reason it was rejected (diagnostics, tests).
struct HelixCandidate {
  HelixPatternMeasurement m;
  std::string reject;  // empty when accepted
};

class HelixTracker {
 public:
  // Without a calibration only measurePattern() works; detect() reports "not_calibrated".
  explicit HelixTracker(const HelixTrackerParams& p = {},
                        std::optional<HelixCalibration> calibration = std::nullopt);
  const HelixTrackerParams& params() const { return p_; }
  const std::optional<HelixCalibration>& calibration() const { return cal_; }

  // Reasons when there is no detection: "bad_image" (not 8-bit grey or empty),
  // "not_calibrated", "camera_mismatch" (size or intrinsics differ from the calibration's),
  // "no_pattern" (no column matches), then the best candidate's: "too_few_columns", "width",
  // "out_of_range" (row outside the table), "span_mismatch", "no_helix",
  // "helix_inconsistent"; or "ambiguous" (two accepted candidates).
  TrackerResult detect(const cv::Mat& gray, const CameraIntrinsics& k, double pan) const;

  // Steps 1-2 only: the best pattern candidate's measurement (no table needed), or nullopt.
  // `reason` (optional) gets why there is none. The image is measured as it is (level it first
  // with HelixLevelling if the camera needs it).
  std::optional<HelixPatternMeasurement> measurePattern(const cv::Mat& gray,
                                                        const CameraIntrinsics& k,
                                                        std::string* reason = nullptr) const;

  // Heights of the edges used (top of the top stripe first, downwards; 2 per stripe but one
  // for the bottom stripe), their mean and their span (top minus bottom).
  const std::vector<double>& edgeHeights() const { return edge_z_; }
  double edgeMeanHeight() const { return edge_mean_; }
  double edgeSpan() const { return edge_z_.front() - edge_z_.back(); }

  // Body azimuth offset of the point where a ray δ (rad, CCW) from the direction of a cylinder
  // of radius r at distance d meets it, from the point facing the camera; nullopt if it misses.
  static std::optional<double> azimuthOffset(double d, double r, double delta, double* range);

 private:
  struct Planes;     // the transposed image and its local max / min (one row per column)
  struct Run;        // a dark or light run of one column
  struct ColumnFit;  // one column's match of the stripe signature
  struct Pattern;    // adjacent matching columns
  Planes prepare(const cv::Mat& gray) const;
  // Runs of column u from row j_begin down.
  void columnRuns(const Planes& pl, int u, int j_begin, std::vector<Run>* runs) const;
  // Candidates; the stripes are searched from row j_begin down (below the horizon when the
  // camera is above them).
  std::vector<Pattern> findPatterns(const Planes& pl, const CameraIntrinsics& k, int j_begin) const;
  // Step 1: the matches of the stripe signature in every column (ascending u).
  std::vector<ColumnFit> columnFits(const Planes& pl, int j_begin) const;
  // Column u's match of the signature starting at run i (v: scratch, one entry per edge), or
  // none when the runs there do not form the stripes.
  std::optional<ColumnFit> signatureAt(const std::vector<Run>& runs, int i, int u,
                                       std::vector<double>& v) const;
  // Step 2: adjacent columns chained into patterns when their rows and scale agree.
  std::vector<Pattern> chainColumns(const std::vector<ColumnFit>& fits) const;
  // The pattern's bounds, bearing, row, span and fit figures from its columns.
  void measurePattern(const CameraIntrinsics& k, Pattern* pt) const;
  // Step 3: ρ from span and row, its sigma from pixel noise and tilt, and whether the row is
  // where a camera within its tilt would see the span's pattern; nullopt when the span is
  // outside the table.
  struct Range {
    double rho = 0, sigma = 0;
    double pitch = 0;  // rad, the image's tilt up from level that the row shows
    bool consistent = false;
  };
  std::optional<Range> fusedDistance(const Pattern& pat, const CameraIntrinsics& k) const;
  // Step 4 for one pattern at distance rho (relative sigma of its scale), the image pitched by
  // `pitch`: the body azimuth facing the camera, or the reason.
  std::optional<double> helixAzimuth(const Planes& pl, const Pattern& pat,
                                     const CameraIntrinsics& k, double rho, double rel_scale_sigma,
                                     double pitch, int* used, std::string* reason) const;

  HelixTrackerParams p_;
  std::optional<HelixCalibration> cal_;
  HelixLevelling levelling_;
  std::vector<double> edge_z_;
  double edge_mean_ = 0.0;
  double edge_szz_ = 0.0;         // sum of (z - edge_mean_)^2 over the edges
  double thinnest_stripe_ = 1e9;  // m
};

}  // namespace tether::tracker
