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

// J^T J of the pixel residuals over (x, y, theta) (central differences: three parameters),
// the gradient J^T r and the sum of squared residuals.
Eigen::Matrix3d planarInformation(const common::Pose2& pose, const std::vector<Correspondence>& cs,
                                  const std::vector<int>& use, const CameraMount& mount,
                                  const landmarks::CameraInfo& camera, Eigen::Vector3d* g,
                                  double* sse) {
  auto residual = [&](const common::Pose2& q, const Correspondence& c, Eigen::Vector2d* r) {
    const auto uv = projectCamera(cameraPose(q, mount).toCamera(c.point), camera);
    if (!uv) return false;
    *r = *uv - c.uv;
    return true;
  };
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  g->setZero();
  *sse = 0.0;
  const double h[3] = {1e-5, 1e-5, 1e-6};
  for (int k : use) {
    Eigen::Vector2d r0;
    if (!residual(pose, cs[k], &r0)) continue;
    Eigen::Matrix<double, 2, 3> J;
    bool ok = true;
    for (int d = 0; d < 3 && ok; ++d) {
      Eigen::Vector3d a = pose.vector(), b = pose.vector();
      a[d] += h[d];
      b[d] -= h[d];
      Eigen::Vector2d ra = Eigen::Vector2d::Zero(), rb = Eigen::Vector2d::Zero();
      ok = residual(common::Pose2::fromVector(a), cs[k], &ra) &&
           residual(common::Pose2::fromVector(b), cs[k], &rb);
      J.col(d) = (ra - rb) / (2 * h[d]);
    }
    if (!ok) continue;
    H += J.transpose() * J;
    *g += J.transpose() * r0;
    *sse += r0.squaredNorm();
  }
  return H;
}

}  // namespace

common::Pose2 refinePlanar(const common::Pose2& start, const std::vector<Correspondence>& cs,
                           const std::vector<int>& use, const CameraMount& mount,
                           const landmarks::CameraInfo& camera, Eigen::Matrix3d* covariance,
                           double* rms_px) {
  common::Pose2 pose = start;
  Eigen::Vector3d g;
  double sse = 0.0;
  for (int it = 0; it < 10; ++it) {
    const Eigen::Matrix3d H = planarInformation(pose, cs, use, mount, camera, &g, &sse);
    // A little damping keeps a step from a poor start (two noisy points) bounded.
    const Eigen::Vector3d step =
        (H + 1e-6 * H.diagonal().asDiagonal().toDenseMatrix() + 1e-9 * Eigen::Matrix3d::Identity())
            .ldlt()
            .solve(-g);
    if (!step.allFinite()) break;
    common::Pose2 next = common::Pose2::fromVector(pose.vector() + step);
    double sse_next = 0.0;
    Eigen::Vector3d g_next;
    planarInformation(next, cs, use, mount, camera, &g_next, &sse_next);
    if (sse_next > sse) break;
    pose = next;
    if (step.head<2>().norm() < 1e-6 && std::abs(step.z()) < 1e-7) break;
  }
  const Eigen::Matrix3d H = planarInformation(pose, cs, use, mount, camera, &g, &sse);
  const double rms = use.empty() ? 0.0 : std::sqrt(sse / use.size());
  if (rms_px) *rms_px = rms;
  if (covariance) {
    const double sigma = std::max(0.5, rms);
    *covariance = (H / (sigma * sigma) + 1e-12 * Eigen::Matrix3d::Identity()).inverse();
  }
  return pose;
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
  // Refine on the inliers, twice: the hypothesis' ranges are rough.
  for (int round = 0; round < 2; ++round) {
    const auto in = inliersOf(best, cs, mount, camera, p.inlier_px, nullptr);
    if (in.size() < 3) return out;
    best = refinePlanar(best, cs, in, mount, camera, nullptr, nullptr);
  }
  out.inliers = inliersOf(best, cs, mount, camera, p.inlier_px, nullptr);
  out.pose = refinePlanar(best, cs, out.inliers, mount, camera, &out.covariance, &out.rms_px);
  out.ok = out.inliers.size() >= 3 && withinHint(out.pose, p);
  return out;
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
  double rms_planar = 0.0;
  // The covariance of the planar reading: from the planar residuals at that pose, unmoved.
  Eigen::Vector3d g;
  double sse_planar = 0.0;
  const Eigen::Matrix3d H =
      planarInformation(out.pose, cs, out.inliers, mount, camera, &g, &sse_planar);
  rms_planar = std::sqrt(sse_planar / out.inliers.size());
  const double sigma = std::max(0.5, rms_planar);
  out.covariance = (H / (sigma * sigma) + 1e-12 * Eigen::Matrix3d::Identity()).inverse();
  out.ok = withinHint(out.pose, p);
  return out;
}

}  // namespace tether::features
