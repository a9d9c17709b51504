#include "features/capture_attitude.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

namespace tether::features {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// rms pixel error of the sightings in front of the camera, and how many those are.
double rmsError(const CameraPose& cam, const std::vector<PointSighting>& s,
                const landmarks::CameraInfo& camera, int* used) {
  double sum = 0.0;
  *used = 0;
  for (const auto& o : s) {
    const auto uv = projectCamera(cam.toCamera(o.point), camera);
    if (!uv) continue;
    sum += (*uv - o.uv).squaredNorm();
    ++*used;
  }
  return *used ? std::sqrt(sum / *used) : 0.0;
}

}  // namespace

AttitudeRefinement refineCaptureAttitude(const CameraPose& start,
                                         const std::vector<PointSighting>& sightings,
                                         const landmarks::CameraInfo& camera,
                                         const AttitudeParams& p) {
  AttitudeRefinement out;
  out.camera = start;
  out.rms_before_px = rmsError(start, sightings, camera, &out.sightings);
  out.rms_after_px = out.rms_before_px;
  if (out.sightings < p.min_sightings) return out;
  const Eigen::Vector3d centre = start.centre();
  const double prior_w = 1.0 / (p.prior_sigma_rad * p.prior_sigma_rad);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  // R = exp(w) * R_start
  for (int it = 0; it < p.iterations; ++it) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX())
            .toRotationMatrix() *
        start.R;
    Eigen::Matrix3d H = prior_w * Eigen::Matrix3d::Identity();
    Eigen::Vector3d g = prior_w * w;
    for (const auto& o : sightings) {
      const Eigen::Vector3d pc = R * (o.point - centre);
      if (!(pc.z() > 0.01)) continue;
      const double iz = 1.0 / pc.z();
      const Eigen::Vector2d r(camera.cx + camera.fx * pc.x() * iz - o.uv.x(),
                              camera.cy + camera.fy * pc.y() * iz - o.uv.y());
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << camera.fx * iz, 0, -camera.fx * pc.x() * iz * iz, 0, camera.fy * iz,
          -camera.fy * pc.y() * iz * iz;
      // A small rotation dw in the camera frame moves pc by dw x pc = -[pc]x dw.
      const Eigen::Matrix<double, 2, 3> J = dproj * -skew(pc);
      const double e = r.norm();
      const double weight = e <= p.huber_px ? 1.0 : p.huber_px / e;
      H += weight * J.transpose() * J;
      g += weight * J.transpose() * r;
    }
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    if (!step.allFinite()) break;
    w += step;  // to first order: the rotations are a degree or two
    if (step.norm() < 1e-7) break;
  }
  out.rotation = w;
  out.camera.R =
      Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX())
          .toRotationMatrix() *
      start.R;
  out.camera.t = -out.camera.R * centre;
  int used = 0;
  out.rms_after_px = rmsError(out.camera, sightings, camera, &used);
  return out;
}

}  // namespace tether::features
