#pragma once
// A camera image drawn into a box of the viewer's frame, with a title, its age in message time
// and, on the base camera, the helix tracker's detection as a bearing line.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "viewer/view_state.h"

namespace tether::viewer {

// Image column (px, in the camera image) of a target seen at `bearing` (rad, counter-clockwise
// from the robot's heading, as tracker_t.phi) by a pinhole camera panned by frame.pan:
//   u = cx - fx * tan(bearing - pan)
// (camera x points right, so a target to the left has a smaller u). Nothing when the
// intrinsics are unknown (fx <= 0) or the target is not in front of the camera.
std::optional<double> bearingColumn(const CameraFrame& frame, double bearing);

struct HelixMark {
  double bearing = 0.0;  // rad, tracker_t.phi
  double rho = 0.0;      // m
};

// Where drawCameraPanel puts an image of `image` size inside `area` (canvas coordinates):
// below an 18 px title line, scaled to fit with its aspect ratio, centred horizontally.
cv::Rect cameraImageRect(const cv::Rect& area, const cv::Size& image);

// Draws into canvas(area): title line, then the image scaled to fit (aspect kept), or a grey
// "no image" box. `now_utime` (message time) gives the image's age in the title.
void drawCameraPanel(cv::Mat& canvas, const cv::Rect& area, const std::string& title,
                     const std::optional<CameraFrame>& frame, int64_t now_utime,
                     const std::optional<HelixMark>& helix = std::nullopt);

}  // namespace tether::viewer
