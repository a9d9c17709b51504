#pragma once
// A calibration chessboard held in front of a simulated camera at many poses, as a user does
// to calibrate a real one: the images go through the camera exactly as every other image does
// (true lens, vignetting, exposure, noise, JPEG), with the room behind the board.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "common/pose2.h"
#include "sim/camera_renderer.h"

namespace tether::sim {

struct Chessboard {
  int inner_cols = 9, inner_rows = 6;  // inner corners (OpenCV's pattern size), as opencv-doc's
  double square_m = 0.025;             // sample board (left01..14.jpg)
  double margin_squares = 1.0;         // white border around the squares
  double white = 0.85, black = 0.06;   // reflectance
};

// The board's frame is OpenCV's object frame: origin at the first inner corner, x along a row
// of corners, y down the columns, z away from the viewer.
struct BoardPlacement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world from board
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        // m, world frame
};

// `count` placements in front of the camera at `camera`, seeded: 0.35 to 0.8 m away for a
// 60 deg lens (scaled with the focal length), turned up to 40 deg about each axis, the board's
// centre anywhere in the middle 80 % of the image and the whole board 10 px inside the image
// the camera actually takes (true mount and lens), as a user framing it would hold it.
std::vector<BoardPlacement> chessboardPlacements(const common::Pose2& camera,
                                                 const CameraModel& model, const Chessboard& board,
                                                 int count, uint64_t seed);

// Draws the board (anti-aliased, 3x3 samples per pixel) into a level view's radiance.
RadianceOverlay chessboardOverlay(const Chessboard& board, const BoardPlacement& placement);

// The camera's images of the board at each placement, as delivered (renderCamera with the
// board drawn in front of the room); effects and rng as for renderCamera.
std::vector<cv::Mat> renderChessboardViews(const World& world, const common::Pose2& camera,
                                           const CameraModel& model, const Chessboard& board,
                                           const std::vector<BoardPlacement>& placements,
                                           const RenderEffects& effects, std::mt19937_64* rng);

// The simulated camera's true calibration (for evaluating an estimate; a real camera has none).
common::CameraCalibration trueCalibration(const CameraModel& model);

}  // namespace tether::sim
