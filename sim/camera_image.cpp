// The camera as a device (camera_renderer.h): the scene's level view seen through the camera's
// optics, vignetting, automatic exposure, blur, gain, noise and JPEG.
#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/camera_renderer.h"

namespace tether::sim {

RobotBody robotBody(const RobotSpec& spec, const common::Pose2& pose, bool helix_target) {
  RobotBody b;
  b.pose = pose;
  b.radius = spec.radius;
  b.height = spec.body_height;
  b.helix_target = helix_target;
  return b;
}

RenderEffects jitteredEffects(double gain_jitter, double offset_jitter, double noise_sigma,
                              std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  RenderEffects fx;
  fx.gain = std::clamp(1.0 + gain_jitter * n(rng), 0.6, 1.4);
  fx.offset = offset_jitter * n(rng);
  fx.noise_sigma = noise_sigma;
  return fx;
}

namespace {

// Radiance (CV_32F) to the 8-bit image: motion blur, gain and offset, sensor noise, saturation.
cv::Mat finishImage(cv::Mat img, const RenderEffects& fx, std::mt19937_64* rng) {
  if (fx.blur_px >= 1.0) {
    const int k = std::max(1, static_cast<int>(std::lround(fx.blur_px)));
    cv::blur(img, img, cv::Size(k, 1), cv::Point(-1, -1), cv::BORDER_REPLICATE);
  }
  cv::Mat out;
  img.convertTo(img, CV_32F, 255.0 * fx.gain, fx.offset);
  if (rng && fx.noise_sigma > 0) {
    cv::RNG cvrng((*rng)());
    cv::Mat noise(img.size(), CV_32F);
    cvrng.fill(noise, cv::RNG::NORMAL, 0.0, fx.noise_sigma);
    img += noise;
  }
  img.convertTo(out, CV_8U);  // saturates to [0, 255]
  return out;
}

// The gain a converged automatic exposure sets: a centre-weighted mean (the middle half of the
// image counts 60 %, the whole image 40 %) driven to the target, in the exposure steps.
double autoExposureGain(const cv::Mat& radiance, const AutoExposure& ae) {
  const cv::Rect centre(radiance.cols / 4, radiance.rows / 4, radiance.cols / 2, radiance.rows / 2);
  const double metered =
      255.0 * (0.6 * cv::mean(radiance(centre))[0] + 0.4 * cv::mean(radiance)[0]);
  double ev = std::log2(ae.target / std::max(metered, 1e-3));
  if (ae.step_ev > 0.0) ev = std::round(ev / ae.step_ev) * ae.step_ev;
  return std::clamp(std::exp2(ev), ae.min_gain, ae.max_gain);
}

}  // namespace

cv::Mat renderSensorImage(const World& world, const common::Pose2& camera, const CameraModel& model,
                          const std::vector<RobotBody>& robots, const RenderEffects& effects,
                          std::mt19937_64* rng, const RadianceOverlay& overlay) {
  const CameraErrors& e = model.errors;
  if (!e.any() && model.tilt == 0.0) {
    // A level ideal camera is the level view itself.
    LevelView view;
    view.position = Eigen::Vector3d(camera.x, camera.y, model.height_m);
    view.yaw = camera.theta;
    view.k = model.intrinsics();
    view.width = model.width;
    view.height = model.height;
    cv::Mat radiance = renderLevelRadiance(world, view, robots, effects.time_s);
    if (overlay) overlay(view, &radiance);
    return finishImage(radiance, effects, rng);
  }
  Eigen::Vector2d body_tilt = Eigen::Vector2d::Zero();
  if (rng && e.rocking.per_image > 0.0) {
    std::normal_distribution<double> n(0.0, e.rocking.per_image);
    body_tilt.x() = n(*rng);
    body_tilt.y() = n(*rng);
  }
  const LevelWarp warp =
      levelWarp(trueCameraPose(camera, model, body_tilt), model, effects.yaw_rate);
  cv::Mat level = renderLevelRadiance(world, warp.view, robots, effects.time_s);
  if (overlay) overlay(warp.view, &level);
  cv::Mat radiance;
  cv::remap(level, radiance, warp.map_u, warp.map_v, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  const std::shared_ptr<const PixelRays> rays = pixelRays(model);
  if (!rays->vignetting.empty()) radiance = radiance.mul(rays->vignetting);
  RenderEffects fx = effects;
  if (e.exposure.enabled) fx.gain *= autoExposureGain(radiance, e.exposure);
  return finishImage(radiance, fx, rng);
}

std::vector<uint8_t> encodeJpeg(const cv::Mat& gray, int quality) {
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", gray, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return bytes;
}

cv::Mat jpegRoundTrip(const cv::Mat& gray, int quality) {
  if (quality <= 0) return gray;
  return cv::imdecode(encodeJpeg(gray, quality), cv::IMREAD_GRAYSCALE);
}

cv::Mat renderCamera(const World& world, const common::Pose2& camera, const CameraModel& model,
                     const std::vector<RobotBody>& robots, const RenderEffects& effects,
                     std::mt19937_64* rng) {
  return jpegRoundTrip(renderSensorImage(world, camera, model, robots, effects, rng),
                       model.errors.jpeg_quality);
}

}  // namespace tether::sim
