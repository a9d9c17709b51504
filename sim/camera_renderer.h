#pragma once
// A geometric ray-casting camera (level pinhole camera; see camera_model.h for the exact
// intrinsics convention). Walls and box faces are vertical, so one ray per image column finds
// every surface the column sees (each surface is rasterised over the columns it spans); each
// pixel of the column then takes its height on the nearest surface covering it. Floor and
// ceiling are computed per pixel analytically (plane depth depends on the row only).
// Textures are sampled bilinearly from a mip level matched to the pixel footprint.
// Drawn: textured or plain walls with posters, boxes, shaded floor (tiles, optional photo) and
// ceiling (light panels), robot bodies, the helix target (common::HelixTarget) and, when
// asked, the three-plane target. Then optical blur, gain/offset and sensor noise.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <vector>

#include "common/pose2.h"
#include "sim/camera_model.h"
#include "sim/world.h"

namespace tether::sim {

// Per-image photometric effects. Intensities are in grey levels of the 8-bit output.
struct RenderEffects {
  double gain = 1.0;         // multiplies the rendered radiance
  double offset = 0.0;       // grey levels added after the gain
  double noise_sigma = 0.0;  // grey levels, Gaussian per pixel
  double blur_px = 0.0;      // horizontal motion blur length in pixels (0: sharp)
};

struct RobotBody {
  common::Pose2 pose;
  bool helix_target = false;        // the explorer's visual target (paper Fig. 1.3)
  bool three_plane_target = false;  // the explorer's laser target fins
  double radius = 0.2;              // m, body cylinder
  double height = 0.3;              // m
  double intensity = 0.22;          // body shade
};

// Renders one 8-bit grey image of size model.width x model.height. `camera` is the camera's
// world pose (robot pose composed with any pan). rng may be null (no noise). Throws
// std::invalid_argument if model.tilt is not 0.
cv::Mat renderCamera(const World& world, const common::Pose2& camera, const CameraModel& model,
                     const std::vector<RobotBody>& robots, const RenderEffects& effects,
                     std::mt19937_64* rng);

// Where the world point p = (x, y, z) projects: pixel (u, v) (pixel centres at integers), or
// nothing if it is not in front of the camera. Exact pinhole projection including tilt.
std::optional<Eigen::Vector2d> projectPoint(const common::Pose2& camera, const CameraModel& model,
                                            const Eigen::Vector3d& p);

}  // namespace tether::sim
