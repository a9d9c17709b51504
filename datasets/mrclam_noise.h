#pragma once
// The noise of an MRCLAM dataset's sensors, estimated from the data against the motion-capture
// ground truth: the range-bearing camera's (with the correlation of consecutive residuals) and
// the odometry's.

#include <Eigen/Core>
#include <cstdint>

#include "datasets/mrclam_dataset.h"
#include "fusion/odometry_noise.h"

namespace tether::datasets {

// Range-bearing noise of the dataset's camera, from residuals against ground truth.
// sigma_range(r) = range_sigma_m + range_sigma_per_m * r (the range comes from the apparent size
// of a barcode, so its error grows with the distance); sigma_bearing is constant. Both are
// multiplied by their correlation inflation sqrt((1 + rho) / (1 - rho)), rho the correlation of
// consecutive residuals of the same observer-subject pair: a filter that treats correlated
// errors as independent would otherwise count the same error many times.
struct MeasurementNoise {
  double range_sigma_m = 0.05;
  double range_sigma_per_m = 0.03;
  double bearing_sigma_rad = 0.02;
  double range_inflation = 1.0;
  double bearing_inflation = 1.0;
  double range_bias_m = 0.0;       // median residual (reported, not corrected)
  double bearing_bias_rad = 0.0;   // median residual (reported, not corrected)
  double range_correlation = 0.0;  // rho of consecutive residuals (same pair, < 1 s apart)
  double bearing_correlation = 0.0;
  int64_t samples = 0;  // residuals used

  // The observation covariance used by the filters for a measurement at this range.
  Eigen::Matrix2d covariance(double range) const;
};

// Robust estimates from every measurement whose observer and subject have ground truth at its
// time: per 1 m range bin, the standard deviation of the residuals within 3 MAD-sigmas of the
// median (the far tail is misdetections, which the gate rejects; a plain standard deviation
// would be dominated by them); a weighted line through the range bins; the bearing likewise
// over all bins; the lag-one correlations of the clipped residuals.
MeasurementNoise estimateMeasurementNoise(const MrclamDataset& ds);

// Odometry noise coefficients fitted to the ground truth: over windows of `window_s`, the error
// of the dead-reckoned increment against the true increment (robot frame), squared, regressed
// (least squares, non-negative) on the distance and the angle of the window. `inflation`
// multiplies the fit (unmodelled correlation, e.g. a wheel slipping for seconds).
fusion::OdometryNoise estimateOdometryNoise(const MrclamDataset& ds, double window_s = 1.0,
                                            double inflation = 2.0);

}  // namespace tether::datasets
