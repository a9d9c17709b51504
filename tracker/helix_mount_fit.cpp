#include "tracker/helix_mount_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tracker/helix_levelling.h"

namespace tether::tracker {

double helixCentralDepth(double d, double r, double central_fraction) {
  // The silhouette spans ±asin(r/d) about the axis; the central part ±fraction of that.
  const double half = 0.5 * central_fraction * std::asin(std::min(1.0, r / d));
  constexpr int kSteps = 9;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double delta = half * (2.0 * i / (kSteps - 1) - 1.0);
    const double sd = d * std::sin(delta);
    sum += d * std::cos(delta) - std::sqrt(std::max(0.0, r * r - sd * sd));
  }
  return sum / kSteps;
}

namespace {

// Normalized image coordinates (OpenCV: x right, y down) of a point given in the level camera's
// base axes (x forward, y left, z up), seen by the mounted camera.
Eigen::Vector2d project(const cv::Matx33d& level_from_cam, const Eigen::Vector3d& p_base) {
  const cv::Vec3d level(-p_base.y(), -p_base.z(), p_base.x());
  const cv::Vec3d c = level_from_cam.t() * level;
  return {c[0] / c[2], c[1] / c[2]};
}

// Residuals of one observation for parameters (yaw, pitch, roll, height): the pattern centre's
// horizontal and vertical angle, and the slope of its rows.
Eigen::Vector3d residual(const HelixMountObservation& o, const Eigen::Vector4d& x,
                         const common::CameraIntrinsics& k, double zm, double radius,
                         double central) {
  const cv::Matx33d r = levelFromCamera({x(0), x(1), x(2)});
  const double depth = helixCentralDepth(o.distance, radius, central);
  const Eigen::Vector3d dir(std::cos(o.bearing), std::sin(o.bearing), 0.0);
  const Eigen::Vector3d side(-dir.y(), dir.x(), 0.0);
  const Eigen::Vector3d p = depth * dir + Eigen::Vector3d(0, 0, zm - x(3));
  const Eigen::Vector2d c = project(r, p);
  const double e = 0.02 * depth;  // a short piece of the horizontal edge through the centre
  const Eigen::Vector2d a = project(r, p - e * side), b = project(r, p + e * side);
  const double slope = (b.y() - a.y()) / (b.x() - a.x()) * k.fy / k.fx;
  // Observed: the measurement's angle and axis-corrected row back to the image point.
  const double ox = -std::tan(o.measured_bearing);
  const double oy = o.row_px / (k.fy * std::cos(o.measured_bearing));
  return {c.x() - ox, c.y() - oy, std::atan(slope) - std::atan(o.row_slope)};
}

}  // namespace

HelixMountFit fitHelixMount(const std::vector<HelixMountObservation>& obs,
                            const common::CameraIntrinsics& k, double zm, double radius,
                            double central, double initial_height) {
  if (obs.size() < 8) {
    throw std::invalid_argument("helix mount fit: " + std::to_string(obs.size()) +
                                " observations, at least 8 needed");
  }
  Eigen::Vector4d x(0, 0, 0, initial_height);
  const int n = static_cast<int>(obs.size());
  for (int iter = 0; iter < 30; ++iter) {
    Eigen::MatrixXd J(3 * n, 4);
    Eigen::VectorXd f(3 * n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d r0 = residual(obs[i], x, k, zm, radius, central);
      f.segment<3>(3 * i) = r0;
      for (int j = 0; j < 4; ++j) {
        Eigen::Vector4d xh = x;
        xh(j) += 1e-6;
        J.block<3, 1>(3 * i, j) = (residual(obs[i], xh, k, zm, radius, central) - r0) / 1e-6;
      }
    }
    const Eigen::Vector4d step = (J.transpose() * J).ldlt().solve(-J.transpose() * f);
    if (!step.allFinite()) throw std::invalid_argument("helix mount fit: singular");
    x += step;
    if (step.norm() < 1e-10) break;
  }
  HelixMountFit fit;
  fit.mount = {x(0), x(1), x(2)};
  fit.camera_height = x(3);
  fit.observations = n;
  double sr = 0, ss = 0;
  for (const auto& o : obs) {
    const Eigen::Vector3d r = residual(o, x, k, zm, radius, central);
    sr += r.y() * r.y();
    ss += r.z() * r.z();
  }
  fit.rms_row_rad = std::sqrt(sr / n);
  fit.rms_slope_rad = std::sqrt(ss / n);
  if (!x.allFinite() || std::abs(x(0)) > 0.3 || std::abs(x(1)) > 0.3 || std::abs(x(2)) > 0.3) {
    throw std::invalid_argument(
        "helix mount fit: no plausible mount (yaw, pitch, roll beyond 17 "
        "deg); are the observations' distances and bearings right?");
  }
  return fit;
}

}  // namespace tether::tracker
