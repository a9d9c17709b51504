#include "datasets/mrclam_noise.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "datasets/mrclam_odometry_track.h"
#include "fusion/range_bearing.h"

namespace tether::datasets {

using common::Pose2;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

// Non-negative least squares y ~ a*x1 + b*x2 (two unknowns).
std::pair<double, double> fitNonNegative(const std::vector<double>& y,
                                         const std::vector<double>& x1,
                                         const std::vector<double>& x2) {
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (size_t k = 0; k < y.size(); ++k) {
    s11 += x1[k] * x1[k];
    s12 += x1[k] * x2[k];
    s22 += x2[k] * x2[k];
    b1 += x1[k] * y[k];
    b2 += x2[k] * y[k];
  }
  const double det = s11 * s22 - s12 * s12;
  double a = 0, b = 0;
  if (det > 1e-12 * s11 * s22) {
    a = (b1 * s22 - b2 * s12) / det;
    b = (s11 * b2 - s12 * b1) / det;
  }
  if (a < 0 || b < 0 || det <= 1e-12 * s11 * s22) {
    // One of the two alone, whichever fits better.
    const double a1 = s11 > 0 ? std::max(0.0, b1 / s11) : 0.0;
    const double b1s = s22 > 0 ? std::max(0.0, b2 / s22) : 0.0;
    const double r1 = -2 * a1 * b1 + a1 * a1 * s11, r2 = -2 * b1s * b2 + b1s * b1s * s22;
    if (r1 <= r2) {
      a = a1;
      b = 0;
    } else {
      a = 0;
      b = b1s;
    }
  }
  return {a, b};
}

}  // namespace

Eigen::Matrix2d MeasurementNoise::covariance(double range) const {
  const double sr = range_inflation * (range_sigma_m + range_sigma_per_m * std::max(range, 0.0));
  const double sb = bearing_inflation * bearing_sigma_rad;
  return Eigen::Vector2d(sr * sr, sb * sb).asDiagonal();
}

namespace {

struct Residual {
  int64_t utime;
  int observer, subject;
  double range, dr, db;
};

// Median and 1.4826 MAD.
std::pair<double, double> robustCenterScale(const std::vector<double>& v) {
  const double med = median(v);
  std::vector<double> a;
  a.reserve(v.size());
  for (double x : v) a.push_back(std::fabs(x - med));
  return {med, 1.4826 * median(a)};
}

// Standard deviation of the values within 3 robust sigmas of the median.
double clippedStd(const std::vector<double>& v) {
  const auto [med, mad] = robustCenterScale(v);
  double s2 = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::fabs(x - med) <= 3.0 * mad) {
      s2 += (x - med) * (x - med);
      ++n;
    }
  }
  return n > 1 ? std::sqrt(s2 / (n - 1)) : mad;
}

}  // namespace

MeasurementNoise estimateMeasurementNoise(const MrclamDataset& ds) {
  std::vector<Residual> res;
  for (int i = 0; i < ds.numRobots(); ++i) {
    for (const auto& m : ds.robots[i].measurements) {
      const auto obs = interpolateTrack(ds.robots[i].groundtruth, m.utime);
      if (!obs) continue;
      Eigen::Vector2d target;
      if (ds.isRobot(m.subject)) {
        const auto p = interpolateTrack(ds.robots[m.subject - 1].groundtruth, m.utime);
        if (!p) continue;
        target = p->translation();
      } else if (ds.landmarks.count(m.subject)) {
        target = ds.landmarks.at(m.subject).position;
      } else {
        continue;
      }
      if ((target - obs->translation()).norm() < 1e-6) continue;
      const Eigen::Vector2d h = fusion::predictRangeBearing(*obs, target);
      const Eigen::Vector2d r = fusion::rangeBearingResidual({m.range, m.bearing}, h);
      res.push_back({m.utime, i, m.subject, h.x(), r.x(), r.y()});
    }
  }
  MeasurementNoise n;
  n.samples = static_cast<int64_t>(res.size());
  if (res.size() < 30) {
    throw std::runtime_error(ds.directory + ": too few measurements with ground truth (" +
                             std::to_string(res.size()) + ") to estimate the measurement noise");
  }
  std::vector<double> dr, db;
  std::map<int, std::vector<double>> bins;  // range residuals per 1 m bin
  for (const auto& r : res) {
    dr.push_back(r.dr);
    db.push_back(r.db);
    bins[static_cast<int>(r.range)].push_back(r.dr);
  }
  const auto [rmed, rmad] = robustCenterScale(dr);
  const auto [bmed, bmad] = robustCenterScale(db);
  n.range_bias_m = rmed;
  n.bearing_bias_rad = bmed;
  n.bearing_sigma_rad = std::hypot(clippedStd(db), bmed);  // the bias is not modelled
  // Weighted least-squares line sigma = a + b r through the bins with >= 20 residuals.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [bin, v] : bins) {
    if (v.size() < 20) continue;
    const double w = double(v.size()), x = bin + 0.5, y = std::hypot(clippedStd(v), rmed);
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
  }
  const double det = sw * sxx - sx * sx;
  if (sw > 0 && det > 1e-9 * sw * sxx) {
    n.range_sigma_per_m = std::max(0.0, (sw * sxy - sx * sy) / det);
    n.range_sigma_m = std::max(0.01, (sy - n.range_sigma_per_m * sx) / sw);
  } else {
    n.range_sigma_m = std::hypot(clippedStd(dr), rmed);
    n.range_sigma_per_m = 0.0;
  }
  // Lag-one correlation of consecutive (< 1 s apart) inlier residuals of the same pair.
  std::sort(res.begin(), res.end(), [](const Residual& a, const Residual& b) {
    return std::tie(a.observer, a.subject, a.utime) < std::tie(b.observer, b.subject, b.utime);
  });
  double srr = 0, sr0 = 0, sr1 = 0, sbb = 0, sb0 = 0, sb1 = 0;
  for (size_t k = 1; k < res.size(); ++k) {
    const Residual &a = res[k - 1], &b = res[k];
    if (a.observer != b.observer || a.subject != b.subject || b.utime - a.utime > 1000000) continue;
    const double sa = n.range_sigma_m + n.range_sigma_per_m * a.range;
    const double sb = n.range_sigma_m + n.range_sigma_per_m * b.range;
    const double ra = (a.dr - rmed) / sa, rb = (b.dr - rmed) / sb;
    if (std::fabs(ra) < 3 && std::fabs(rb) < 3) {
      srr += ra * rb;
      sr0 += ra * ra;
      sr1 += rb * rb;
    }
    const double ba = a.db - bmed, bb = b.db - bmed;
    if (std::fabs(ba) < 3 * bmad && std::fabs(bb) < 3 * bmad) {
      sbb += ba * bb;
      sb0 += ba * ba;
      sb1 += bb * bb;
    }
  }
  auto inflation = [](double rho) {
    rho = std::clamp(rho, 0.0, 0.9);
    return std::sqrt((1.0 + rho) / (1.0 - rho));
  };
  n.range_correlation = sr0 > 0 && sr1 > 0 ? srr / std::sqrt(sr0 * sr1) : 0.0;
  n.bearing_correlation = sb0 > 0 && sb1 > 0 ? sbb / std::sqrt(sb0 * sb1) : 0.0;
  n.range_inflation = inflation(n.range_correlation);
  n.bearing_inflation = inflation(n.bearing_correlation);
  (void)rmad;
  return n;
}

fusion::OdometryNoise estimateOdometryNoise(const MrclamDataset& ds, double window_s,
                                            double inflation) {
  std::vector<double> ex2, ey2, et2, dist, rot;
  const int64_t w = std::llround(window_s * 1e6);
  for (const auto& robot : ds.robots) {
    if (robot.odometry.size() < 2) continue;
    OdometryTrack track{integrateOdometry(robot.odometry, Pose2())};
    for (int64_t t = robot.odometry.front().utime; t + w <= robot.odometry.back().utime; t += w) {
      const auto ga = interpolateTrack(robot.groundtruth, t);
      const auto gb = interpolateTrack(robot.groundtruth, t + w);
      if (!ga || !gb) continue;
      const Pose2 d_odo = track.at(t).between(track.at(t + w));
      const Pose2 d_gt = ga->between(*gb);
      const Pose2 e = d_odo.between(d_gt);
      ex2.push_back(e.x * e.x);
      ey2.push_back(e.y * e.y);
      et2.push_back(e.theta * e.theta);
      dist.push_back(std::hypot(d_odo.x, d_odo.y));
      rot.push_back(std::fabs(d_odo.theta));
    }
  }
  if (ex2.size() < 10) {
    throw std::runtime_error(ds.directory + ": too few odometry windows with ground truth (" +
                             std::to_string(ex2.size()) + ") to estimate the odometry noise");
  }
  fusion::OdometryNoise n;
  std::tie(n.forward_per_m, n.forward_per_rad) = fitNonNegative(ex2, dist, rot);
  const std::vector<double> zero(dist.size(), 0.0);
  n.lateral_per_m = fitNonNegative(ey2, dist, zero).first;
  std::tie(n.heading_per_m, n.heading_per_rad) = fitNonNegative(et2, dist, rot);
  n = fusion::scaled(n, inflation);
  // A robot standing still still drifts a little in the data (time stamps, Vicon jitter).
  n.floor_variance = 1e-10;
  return n;
}

}  // namespace tether::datasets
