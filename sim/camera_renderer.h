#pragma once
// A geometric ray-casting camera (see camera_model.h for the exact intrinsics convention). The
// scene is rasterised for a level pinhole view: walls and box faces are vertical, so one ray
// per image column finds every surface the column sees (each surface is rasterised over the
// columns it spans); each pixel of the column then takes its height on the nearest surface
// covering it. Floor and ceiling are computed per pixel analytically (plane depth depends on
// the row only). Textures are sampled bilinearly from a mip level matched to the pixel
// footprint. Drawn: textured or plain walls with posters, boxes, shaded floor (tiles, optional
// photo) and ceiling (light panels, some possibly off), robot bodies and people, the helix
// target (common::HelixTarget) and, when asked, the three-plane target; the scene's lighting
// (intensity, direction, lamps off) applied.
// A camera with a tilt or any error source (model.errors) then sees that level view through its
// optics (camera_optics.h: true pose, lens distortion, rolling shutter), vignetting and
// automatic exposure; a level ideal camera is the level view itself. Then optical blur,
// gain/offset, sensor noise and, when the camera compresses, JPEG.

#include <Eigen/Core>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <vector>

#include "common/pose2.h"
#include "sim/camera_model.h"
#include "sim/camera_optics.h"
#include "sim/world.h"

namespace tether::sim {

// Per-image photometric effects. Intensities are in grey levels of the 8-bit output.
struct RenderEffects {
  double gain = 1.0;         // multiplies the rendered radiance
  double offset = 0.0;       // grey levels added after the gain
  double noise_sigma = 0.0;  // grey levels, Gaussian per pixel
  double blur_px = 0.0;      // horizontal motion blur length in pixels (0: sharp)
  double yaw_rate = 0.0;     // rad/s the camera turns while exposed (rolling shutter)
  double time_s = 0.0;       // s of scene time: where the scene's people are
};

struct RobotBody {
  common::Pose2 pose;
  bool helix_target = false;         // the explorer's visual target (paper Fig. 1.3)
  bool three_plane_target = false;   // the explorer's laser target fins
  double radius = 0.2;               // m, body cylinder
  double height = 0.3;               // m
  double intensity = 0.22;           // body shade
  const Texture* texture = nullptr;  // a person's clothes: wrapped around, tiled upwards
  double texture_scale = 0.5;        // m: height of one copy of the texture
};

// The body of a robot of `spec` at `pose`, with the helix target when asked.
RobotBody robotBody(const RobotSpec& spec, const common::Pose2& pose, bool helix_target = false);

// One frame's gain (1 + gain_jitter N(0, 1), within 0.6-1.4), offset (offset_jitter N(0, 1)
// grey levels) and pixel noise (noise_sigma): a camera's automatic exposure from frame to frame.
RenderEffects jitteredEffects(double gain_jitter, double offset_jitter, double noise_sigma,
                              std::mt19937_64& rng);

// The scene's radiance (CV_32F, nominally [0, 1]) in a level pinhole view, with the people of
// the scene where they are at time_s. (camera_renderer.cpp; the camera functions below are in
// camera_image.cpp.)
cv::Mat renderLevelRadiance(const World& world, const LevelView& view,
                            const std::vector<RobotBody>& robots, double time_s = 0.0);

// Draws into the level view's radiance (CV_32F, [0, 1]) before the camera's optics: things held
// in front of the camera (a calibration chessboard).
using RadianceOverlay = std::function<void(const LevelView& view, cv::Mat* radiance)>;

// Renders one 8-bit grey image of size model.width x model.height, as the camera delivers it
// (JPEG-compressed and decoded when model.errors.jpeg_quality > 0). `camera` is the planar pose
// of the camera's mount (robot pose composed with any pan). rng may be null (no noise, no tilt
// drawn per image).
cv::Mat renderCamera(const World& world, const common::Pose2& camera, const CameraModel& model,
                     const std::vector<RobotBody>& robots, const RenderEffects& effects,
                     std::mt19937_64* rng);
// The same before the camera's JPEG compression (what its sensor saw), with an optional overlay.
cv::Mat renderSensorImage(const World& world, const common::Pose2& camera, const CameraModel& model,
                          const std::vector<RobotBody>& robots, const RenderEffects& effects,
                          std::mt19937_64* rng, const RadianceOverlay& overlay = {});
// The camera's JPEG compression: the bytes at `quality` (1..100), and the image decoded from
// them (quality 0: unchanged).
std::vector<uint8_t> encodeJpeg(const cv::Mat& gray, int quality);
cv::Mat jpegRoundTrip(const cv::Mat& gray, int quality);

// Where the world point p = (x, y, z) projects: pixel (u, v) (pixel centres at integers), or
// nothing if it is not in front of the camera. Exact nominal pinhole projection including
// tilt (model.errors ignored; camera_optics.h projects through the true camera).
std::optional<Eigen::Vector2d> projectPoint(const common::Pose2& camera, const CameraModel& model,
                                            const Eigen::Vector3d& p);

}  // namespace tether::sim
