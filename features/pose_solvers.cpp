#include "features/pose_solvers.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "common/angle.h"

namespace tether::features {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool withinHint(const common::Pose2& pose, const RansacParams& p) {
  return !p.heading_hint ||
         std::abs(common::angleDiff(pose.theta, *p.heading_hint)) <= p.heading_window_rad;
}

// The point in the robot's floor frame (forward, left), m, from its ray's elevation and its
// known height above the camera; nullopt when the ray is too near the horizon to tell.
std::optional<Eigen::Vector2d> floorPoint(const Correspondence& c, const CameraMount& mount,
                                          const landmarks::CameraInfo& camera) {
  const Eigen::Vector3d r = pixelRay(c.uv, camera);
  const double cp = std::cos(mount.tilt_rad), sp = std::sin(mount.tilt_rad);
  const double forward = r.y() * sp + cp, left = -r.x(), up = sp - r.y() * cp;
  const double dz = c.point.z() - mount.height_m;
  if (std::abs(up) < 0.02 || std::abs(dz) < 0.05) return std::nullopt;
  const double s = dz / up;
  if (!(s > 0.0)) return std::nullopt;
  return Eigen::Vector2d(s * forward, s * left);
}

std::vector<int> inliersOf(const common::Pose2& pose, const std::vector<Correspondence>& cs,
                           const CameraMount& mount, const landmarks::CameraInfo& camera, double px,
                           double* cost) {
  std::vector<int> in;
  double sum = 0.0;
  for (size_t k = 0; k < cs.size(); ++k) {
    const double e = reprojectionError(pose, cs[k], mount, camera);
    if (e <= px) in.push_back(static_cast<int>(k));
    sum += std::min(e * e, px * px);  // MSAC: inliers count by their error
  }
  if (cost) *cost = sum;
  return in;
}

}  // namespace

double reprojectionError(const common::Pose2& pose, const Correspondence& c,
                         const CameraMount& mount, const landmarks::CameraInfo& camera) {
  const auto uv = projectCamera(cameraPose(pose, mount).toCamera(c.point), camera);
  return uv ? (*uv - c.uv).norm() : kInf;
}

namespace {

// (x, y, theta, pitch, roll): the robot's planar pose and the camera's attitude beyond its mount
// (a robot rocking on its floor), pitch up, roll about the optical axis.
using Params = Eigen::Matrix<double, 5, 1>;

CameraPose cameraWithAttitude(const Params& v, const CameraMount& mount) {
  CameraMount m = mount;
  m.tilt_rad += v[3];
  CameraPose c = cameraPose(common::Pose2(v[0], v[1], v[2]), m);
  const double cr = std::cos(v[4]), sr = std::sin(v[4]);
  Eigen::Matrix3d roll;
  roll << cr, -sr, 0.0, sr, cr, 0.0, 0.0, 0.0, 1.0;
  c.R = roll * c.R;
  c.t = roll * c.t;
  return c;
}

// J^T J of the pixel residuals over the first n of the parameters (central differences), the
// gradient J^T r and the sum of squared residuals.
Eigen::MatrixXd information(const Params& v, int n, const std::vector<Correspondence>& cs,
                            const std::vector<int>& use, const CameraMount& mount,
                            const landmarks::CameraInfo& camera, Eigen::VectorXd* g, double* sse) {
  auto residual = [&](const Params& q, const Correspondence& c, Eigen::Vector2d* r) {
    const auto uv = projectCamera(cameraWithAttitude(q, mount).toCamera(c.point), camera);
    if (!uv) return false;
    *r = *uv - c.uv;
    return true;
  };
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  *g = Eigen::VectorXd::Zero(n);
  *sse = 0.0;
  const double h[5] = {1e-5, 1e-5, 1e-6, 1e-6, 1e-6};
  for (int k : use) {
    Eigen::Vector2d r0;
    if (!residual(v, cs[k], &r0)) continue;
    Eigen::MatrixXd J(2, n);
    bool ok = true;
    for (int d = 0; d < n && ok; ++d) {
      Params a = v, b = v;
      a[d] += h[d];
      b[d] -= h[d];
      Eigen::Vector2d ra = Eigen::Vector2d::Zero(), rb = Eigen::Vector2d::Zero();
      ok = residual(a, cs[k], &ra) && residual(b, cs[k], &rb);
      J.col(d) = (ra - rb) / (2 * h[d]);
    }
    if (!ok) continue;
    H += J.transpose() * J;
    *g += J.transpose() * r0;
    *sse += r0.squaredNorm();
  }
  return H;
}

// Gauss-Newton over the first n parameters from `v`; the covariance of (x, y, theta) with the
// attitude marginalized (n = 5), and the rms.
Params refine(Params v, int n, const std::vector<Correspondence>& cs, const std::vector<int>& use,
              const CameraMount& mount, const landmarks::CameraInfo& camera,
              Eigen::Matrix3d* covariance, double* rms_px) {
  Eigen::VectorXd g;
  double sse = 0.0;
  for (int it = 0; it < 10; ++it) {
    const Eigen::MatrixXd H = information(v, n, cs, use, mount, camera, &g, &sse);
    // A little damping keeps a step from a poor start (two noisy points) bounded.
    const Eigen::MatrixXd A = H + Eigen::MatrixXd(1e-6 * H.diagonal().asDiagonal()) +
                              1e-9 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd step = A.ldlt().solve(-g);
    if (!step.allFinite()) break;
    Params next = v;
    next.head(n) += step;
    next[2] = common::wrapAngle(next[2]);
    double sse_next = 0.0;
    Eigen::VectorXd g_next;
    information(next, n, cs, use, mount, camera, &g_next, &sse_next);
    if (sse_next > sse) break;
    v = next;
    if (step.head<2>().norm() < 1e-6 && step.tail(n - 2).cwiseAbs().maxCoeff() < 1e-7) break;
  }
  const Eigen::MatrixXd H = information(v, n, cs, use, mount, camera, &g, &sse);
  const double rms = use.empty() ? 0.0 : std::sqrt(sse / use.size());
  if (rms_px) *rms_px = rms;
  if (covariance) {
    const double sigma = std::max(0.5, rms);
    const Eigen::MatrixXd C =
        (H / (sigma * sigma) + 1e-12 * Eigen::MatrixXd::Identity(n, n)).inverse();
    *covariance = C.topLeftCorner<3, 3>();
  }
  return v;
}

Params paramsOf(const common::Pose2& p) {
  Params v = Params::Zero();
  v.head<3>() = p.vector();
  return v;
}

std::vector<int> inliersOf(const Params& v, const std::vector<Correspondence>& cs,
                           const CameraMount& mount, const landmarks::CameraInfo& camera,
                           double px) {
  const CameraPose cam = cameraWithAttitude(v, mount);
  std::vector<int> in;
  for (size_t k = 0; k < cs.size(); ++k) {
    const auto uv = projectCamera(cam.toCamera(cs[k].point), camera);
    if (uv && (*uv - cs[k].uv).norm() <= px) in.push_back(static_cast<int>(k));
  }
  return in;
}

// Refined on the inliers, twice (a hypothesis is rough), then on the final inliers. With the
// attitude estimated the first round takes twice the inlier distance (the hypothesis' attitude
// is the mount's or a P3P's).
PoseSolution refineSolution(Params v, const std::vector<Correspondence>& cs,
                            const CameraMount& mount, const landmarks::CameraInfo& camera,
                            const RansacParams& p) {
  PoseSolution out;
  const int n = p.estimate_attitude ? 5 : 3;
  for (int round = 0; round < 2; ++round) {
    const double px = p.estimate_attitude && round == 0 ? 2.0 * p.inlier_px : p.inlier_px;
    const auto in = inliersOf(v, cs, mount, camera, px);
    if (static_cast<int>(in.size()) < n) return out;
    v = refine(v, n, cs, in, mount, camera, nullptr, nullptr);
  }
  out.inliers = inliersOf(v, cs, mount, camera, p.inlier_px);
  if (static_cast<int>(out.inliers.size()) < n) return out;
  v = refine(v, n, cs, out.inliers, mount, camera, &out.covariance, &out.rms_px);
  out.pose = common::Pose2(v[0], v[1], v[2]);
  if (p.estimate_attitude) {
    PlanarReading a;
    a.pose = out.pose;
    a.tilt_error_rad = v[3];
    a.roll_rad = -v[4];  // planarFromCamera's sign: the camera's right side up
    out.six_dof = a;
  }
  out.ok = withinHint(out.pose, p);
  return out;
}

}  // namespace

common::Pose2 refinePlanar(const common::Pose2& start, const std::vector<Correspondence>& cs,
                           const std::vector<int>& use, const CameraMount& mount,
                           const landmarks::CameraInfo& camera, Eigen::Matrix3d* covariance,
                           double* rms_px) {
  const Params v = refine(paramsOf(start), 3, cs, use, mount, camera, covariance, rms_px);
  return common::Pose2(v[0], v[1], v[2]);
}

PoseSolution solvePlanarRansac(const std::vector<Correspondence>& cs, const CameraMount& mount,
                               const landmarks::CameraInfo& camera, const RansacParams& p) {
  PoseSolution out;
  std::vector<int> usable;
  std::vector<Eigen::Vector2d> local(cs.size());
  for (size_t k = 0; k < cs.size(); ++k) {
    if (const auto q = floorPoint(cs[k], mount, camera)) {
      local[k] = *q;
      usable.push_back(static_cast<int>(k));
    }
  }
  if (usable.size() < 2) return out;
  std::mt19937_64 rng(p.seed);
  std::uniform_int_distribution<size_t> pick(0, usable.size() - 1);
  double best_cost = kInf;
  common::Pose2 best;
  for (int it = 0; it < p.iterations; ++it) {
    const int a = usable[pick(rng)], b = usable[pick(rng)];
    const Eigen::Vector2d dl = local[b] - local[a];
    const Eigen::Vector2d dw = cs[b].point.head<2>() - cs[a].point.head<2>();
    if (a == b || dl.norm() < 0.05) continue;
    const double ratio = dw.norm() / dl.norm();
    if (ratio < 0.7 || ratio > 1.4) continue;  // the two ranges disagree with the map
    const double theta = std::atan2(dw.y(), dw.x()) - std::atan2(dl.y(), dl.x());
    const Eigen::Rotation2Dd rot(theta);
    const Eigen::Vector2d c =
        0.5 * (cs[a].point.head<2>() + cs[b].point.head<2>()) - rot * (0.5 * (local[a] + local[b]));
    const common::Pose2 hyp(c.x(), c.y(), theta);
    if (!withinHint(hyp, p)) continue;
    double cost = 0.0;
    inliersOf(hyp, cs, mount, camera, p.inlier_px, &cost);
    if (cost < best_cost) best_cost = cost, best = hyp;
  }
  if (!std::isfinite(best_cost)) return out;
  if (!p.estimate_attitude) return refineSolution(paramsOf(best), cs, mount, camera, p);
  // A rocking camera's rays miss the planar hypotheses' ranges and every pixel by its tilt, so
  // the 6-DoF AP3P hypothesis competes (read onto the plane, its tilt and roll kept as start).
  PoseSolution from_planar = refineSolution(paramsOf(best), cs, mount, camera, p);
  const PoseSolution p3p = solveP3pRansac(cs, mount, camera, p);
  if (!p3p.ok || !p3p.six_dof) return from_planar;
  Params v = paramsOf(p3p.pose);
  v[3] = p3p.six_dof->tilt_error_rad;
  v[4] = -p3p.six_dof->roll_rad;
  PoseSolution from_p3p = refineSolution(v, cs, mount, camera, p);
  const bool p3p_better =
      from_p3p.ok && (!from_planar.ok || from_p3p.inliers.size() > from_planar.inliers.size());
  return p3p_better ? from_p3p : from_planar;
}

PoseSolution solveP3pRansac(const std::vector<Correspondence>& cs, const CameraMount& mount,
                            const landmarks::CameraInfo& camera, const RansacParams& p) {
  PoseSolution out;
  if (cs.size() < 4) return out;
  std::vector<cv::Point3d> obj;
  std::vector<cv::Point2d> img;
  for (const auto& c : cs) {
    obj.emplace_back(c.point.x(), c.point.y(), c.point.z());
    img.emplace_back(c.uv.x(), c.uv.y());
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> in;
  cv::setRNGSeed(static_cast<int>(p.seed));
  if (!cv::solvePnPRansac(obj, img, K, cv::noArray(), rvec, tvec, false, p.iterations,
                          static_cast<float>(p.inlier_px), 0.999, in, cv::SOLVEPNP_AP3P) ||
      in.size() < 4)
    return out;
  std::vector<cv::Point3d> obj_in;
  std::vector<cv::Point2d> img_in;
  for (int k : in) obj_in.push_back(obj[k]), img_in.push_back(img[k]);
  cv::solvePnPRefineLM(obj_in, img_in, K, cv::noArray(), rvec, tvec);
  cv::Mat Rcv;
  cv::Rodrigues(rvec, Rcv);
  CameraPose cam;
  cv::cv2eigen(Rcv, cam.R);
  cv::cv2eigen(tvec, cam.t);
  // Inliers and their rms under the refined 6-DoF pose.
  double sse = 0.0;
  for (size_t k = 0; k < cs.size(); ++k) {
    const auto uv = projectCamera(cam.toCamera(cs[k].point), camera);
    if (!uv) continue;
    const double e = (*uv - cs[k].uv).norm();
    if (e <= p.inlier_px) out.inliers.push_back(static_cast<int>(k)), sse += e * e;
  }
  if (out.inliers.size() < 4) return out;
  out.rms_px = std::sqrt(sse / out.inliers.size());
  out.six_dof = planarFromCamera(cam, mount);
  out.pose = out.six_dof->pose;
  // The covariance of the planar reading: from the 6-DoF attitude's residuals, its planar part.
  Params v = paramsOf(out.pose);
  v[3] = out.six_dof->tilt_error_rad;
  v[4] = -out.six_dof->roll_rad;  // cameraWithAttitude turns the other way
  Eigen::VectorXd g;
  double sse_at = 0.0;
  const Eigen::MatrixXd H = information(v, 5, cs, out.inliers, mount, camera, &g, &sse_at);
  const double sigma = std::max(0.5, out.rms_px);
  out.covariance =
      Eigen::MatrixXd((H / (sigma * sigma) + 1e-12 * Eigen::MatrixXd::Identity(5, 5)).inverse())
          .topLeftCorner<3, 3>();
  out.ok = withinHint(out.pose, p);
  return out;
}

}  // namespace tether::features
