#include "features/triangulation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace tether::features {
namespace {

Eigen::Vector3d linearSolution(const std::vector<Observation>& obs,
                               const landmarks::CameraInfo& camera) {
  Eigen::MatrixXd A(2 * obs.size(), 4);
  for (size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector3d ray = pixelRay(obs[i].uv, camera);
    Eigen::Matrix<double, 3, 4> P;
    P << obs[i].camera.R, obs[i].camera.t;
    A.row(2 * i) = ray.x() * P.row(2) - P.row(0);
    A.row(2 * i + 1) = ray.y() * P.row(2) - P.row(1);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d X = svd.matrixV().col(3);
  if (std::abs(X[3]) < 1e-12) return Eigen::Vector3d::Constant(std::nan(""));
  return X.head<3>() / X[3];
}

}  // namespace

Triangulated triangulate(const std::vector<Observation>& obs, const landmarks::CameraInfo& camera,
                         int iterations) {
  Triangulated out;
  if (obs.size() < 2) return out;
  Eigen::Vector3d X = linearSolution(obs, camera);
  if (!X.allFinite()) return out;
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const Observation& o : obs) {
      const Eigen::Vector3d p = o.camera.toCamera(X);
      if (!(p.z() > 1e-3)) return out;
      const double iz = 1.0 / p.z();
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << camera.fx * iz, 0, -camera.fx * p.x() * iz * iz, 0, camera.fy * iz,
          -camera.fy * p.y() * iz * iz;
      const Eigen::Matrix<double, 2, 3> J = dproj * o.camera.R;
      const Eigen::Vector2d r =
          Eigen::Vector2d(camera.cx + camera.fx * p.x() * iz, camera.cy + camera.fy * p.y() * iz) -
          o.uv;
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    const Eigen::Vector3d step = H.ldlt().solve(-g);
    if (!step.allFinite()) return out;
    X += step;
    if (step.norm() < 1e-7) break;
  }
  out.position = X;
  double sum = 0.0;
  out.ok = true;
  std::vector<Eigen::Vector3d> rays;
  for (const Observation& o : obs) {
    const auto uv = projectCamera(o.camera.toCamera(X), camera);
    if (!uv) {
      out.ok = false;
      out.errors_px.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    const double e = (*uv - o.uv).norm();
    out.errors_px.push_back(e);
    sum += e * e;
    rays.push_back((X - o.camera.centre()).normalized());
  }
  out.rms_px = std::sqrt(sum / obs.size());
  for (size_t i = 0; i < rays.size(); ++i)
    for (size_t j = i + 1; j < rays.size(); ++j)
      out.max_angle_rad =
          std::max(out.max_angle_rad, std::acos(std::clamp(rays[i].dot(rays[j]), -1.0, 1.0)));
  return out;
}

}  // namespace tether::features
