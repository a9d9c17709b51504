#include "sim/camera_optics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <mutex>
#include <opencv2/calib3d.hpp>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "sim/floor_rocking.h"

namespace tether::sim {

namespace {

Eigen::Matrix3d rotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d rotY(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// Columns: the camera's x (right), y (down), z (forward) in a frame with x forward, z up.
Eigen::Matrix3d cameraAxes() {
  Eigen::Matrix3d a;
  a << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return a;
}

cv::Matx33d cameraMatrix(const common::CameraIntrinsics& k) {
  return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
}

cv::Vec<double, 5> distortionVector(const LensDistortion& d) {
  return {d.k1, d.k2, d.p1, d.p2, d.k3};
}

}  // namespace

CameraPose3 nominalCameraPose(const common::Pose2& camera, const CameraModel& model) {
  CameraPose3 p;
  p.position = Eigen::Vector3d(camera.x, camera.y, model.height_m);
  // Pitching up turns the forward axis towards +z: a rotation of -tilt about the left axis.
  p.rotation = rotZ(camera.theta) * rotY(-model.tilt) * cameraAxes();
  return p;
}

CameraPose3 trueCameraPose(const common::Pose2& camera, const CameraModel& model,
                           const Eigen::Vector2d& body_tilt) {
  const CameraErrors& e = model.errors;
  Eigen::Matrix3d floor = Eigen::Matrix3d::Identity();
  double floor_h = 0.0;
  if (e.rocking.floor_tilt != 0.0) {
    const FloorSurface surface(e.rocking);
    floor = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(),
                                               surface.normal(camera.x, camera.y))
                .toRotationMatrix();
    floor_h = surface.height(camera.x, camera.y);
  }
  const Eigen::Matrix3d body =
      floor * rotZ(camera.theta) * rotY(-body_tilt.x()) * rotX(body_tilt.y());
  const Eigen::Matrix3d mount =
      rotZ(e.mount.yaw) * rotY(-(model.tilt + e.mount.pitch)) * rotX(e.mount.roll);
  CameraPose3 p;
  p.rotation = body * mount * cameraAxes();
  p.position = Eigen::Vector3d(camera.x, camera.y, floor_h) +
               body * Eigen::Vector3d(e.mount.x, e.mount.y, model.height_m + e.mount.z);
  return p;
}

std::optional<Eigen::Vector2d> projectPoint(const CameraPose3& pose, const CameraModel& model,
                                            const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = pose.rotation.transpose() * (p - pose.position);
  if (d.z() <= 1e-9) return std::nullopt;
  const std::vector<cv::Point3d> object{{d.x(), d.y(), d.z()}};
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    cameraMatrix(model.trueIntrinsics()), distortionVector(model.errors.distortion),
                    image);
  return Eigen::Vector2d(image[0].x, image[0].y);
}

namespace {

using RaysKey = std::tuple<int, int, double, double, double, double, double, double, double, double,
                           double, double>;

std::shared_ptr<const PixelRays> computeRays(const CameraModel& model) {
  const int W = model.width, H = model.height;
  const common::CameraIntrinsics k = model.trueIntrinsics();
  auto rays = std::make_shared<PixelRays>();
  rays->x.create(H, W, CV_32F);
  rays->y.create(H, W, CV_32F);
  const LensDistortion& dist = model.errors.distortion;
  if (!dist.any()) {
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        rays->x.at<float>(v, u) = static_cast<float>((u - k.cx) / k.fx);
        rays->y.at<float>(v, u) = static_cast<float>((v - k.cy) / k.fy);
      }
  } else {
    std::vector<cv::Point2d> pixels, normalized;
    pixels.reserve(static_cast<size_t>(W) * H);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) pixels.emplace_back(u, v);
    // OpenCV's default of 5 iterations leaves tenths of a pixel at the corners of a strongly
    // distorted lens; iterate to convergence.
    cv::undistortPoints(
        pixels, normalized, cameraMatrix(k), distortionVector(dist), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const cv::Point2d& n = normalized[static_cast<size_t>(v) * W + u];
        rays->x.at<float>(v, u) = static_cast<float>(n.x);
        rays->y.at<float>(v, u) = static_cast<float>(n.y);
      }
  }
  if (model.errors.vignetting > 0.0) {
    // Fall-off quadratic in the distance from the principal point, 1 - vignetting at the
    // farthest corner.
    double r2max = 0.0;
    for (double u : {0.0, W - 1.0})
      for (double v : {0.0, H - 1.0})
        r2max = std::max(r2max, (u - k.cx) * (u - k.cx) + (v - k.cy) * (v - k.cy));
    rays->vignetting.create(H, W, CV_32F);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const double r2 = (u - k.cx) * (u - k.cx) + (v - k.cy) * (v - k.cy);
        rays->vignetting.at<float>(v, u) =
            static_cast<float>(1.0 - model.errors.vignetting * r2 / r2max);
      }
  }
  return rays;
}

}  // namespace

std::shared_ptr<const PixelRays> pixelRays(const CameraModel& model) {
  const common::CameraIntrinsics k = model.trueIntrinsics();
  const LensDistortion& d = model.errors.distortion;
  const RaysKey key{model.width, model.height, k.fx, k.fy, k.cx, k.cy,
                    d.k1,        d.k2,         d.p1, d.p2, d.k3, model.errors.vignetting};
  static std::mutex mutex;
  static std::map<RaysKey, std::shared_ptr<const PixelRays>> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto rays = computeRays(model);
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > 32) cache.clear();
  cache.emplace(key, rays);
  return rays;
}

LevelWarp levelWarp(const CameraPose3& pose, const CameraModel& model, double yaw_rate) {
  const Eigen::Vector3d axis = pose.rotation.col(2);
  if (std::hypot(axis.x(), axis.y()) < 0.3) {
    throw std::invalid_argument("levelWarp: the camera looks more than 72 deg up or down");
  }
  const double yaw = std::atan2(axis.y(), axis.x());
  const Eigen::Matrix3d level_t = (rotZ(yaw) * cameraAxes()).transpose();
  const std::shared_ptr<const PixelRays> rays = pixelRays(model);
  const int W = model.width, H = model.height;
  const double f = model.trueIntrinsics().fx;
  const double readout = model.errors.rolling_shutter_s;
  LevelWarp warp;
  warp.map_u.create(H, W, CV_32F);
  warp.map_v.create(H, W, CV_32F);
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  Eigen::Matrix3d m = level_t * pose.rotation;
  for (int v = 0; v < H; ++v) {
    if (readout > 0.0 && yaw_rate != 0.0) {
      // Row v is exposed at t = readout (v / (H - 1) - 1/2) from the image's time.
      const double t = readout * (H > 1 ? v / (H - 1.0) - 0.5 : 0.0);
      m = level_t * rotZ(yaw_rate * t) * pose.rotation;
    }
    const float* rx = rays->x.ptr<float>(v);
    const float* ry = rays->y.ptr<float>(v);
    float* mu = warp.map_u.ptr<float>(v);
    float* mv = warp.map_v.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector3d d = m * Eigen::Vector3d(rx[u], ry[u], 1.0);
      if (d.z() < 0.05) {
        throw std::invalid_argument("levelWarp: a pixel's ray is not in front of the level view");
      }
      const double lu = f * d.x() / d.z(), lv = f * d.y() / d.z();
      mu[u] = static_cast<float>(lu);
      mv[u] = static_cast<float>(lv);
      umin = std::min(umin, lu);
      umax = std::max(umax, lu);
      vmin = std::min(vmin, lv);
      vmax = std::max(vmax, lv);
    }
  }
  // A margin of two pixels keeps the bilinear samples inside the view.
  const double cx = 2.0 - std::floor(umin), cy = 2.0 - std::floor(vmin);
  const int lw = static_cast<int>(std::ceil(umax + cx)) + 3;
  const int lh = static_cast<int>(std::ceil(vmax + cy)) + 3;
  if (lw > 4 * W || lh > 4 * H) {
    throw std::invalid_argument("levelWarp: the level view would be " + std::to_string(lw) + "x" +
                                std::to_string(lh) + " px for a " + std::to_string(W) + "x" +
                                std::to_string(H) + " camera (field of view too wide)");
  }
  warp.map_u += cx;
  warp.map_v += cy;
  warp.view.position = pose.position;
  warp.view.yaw = yaw;
  warp.view.k.fx = warp.view.k.fy = f;
  warp.view.k.cx = cx;
  warp.view.k.cy = cy;
  warp.view.width = lw;
  warp.view.height = lh;
  return warp;
}

}  // namespace tether::sim
