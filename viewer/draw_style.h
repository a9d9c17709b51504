#pragma once
// Colours (BGR) and sizes of the viewer's drawing, shared by the renderer, its legend and the
// tests that look for elements by colour.

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace tether::viewer::style {

inline const cv::Scalar kBackground(255, 255, 255);  // as sim::drawTopDownMap
inline const cv::Scalar kGrid(228, 228, 228);
inline const cv::Scalar kText(30, 30, 30);
inline const cv::Scalar kWarning(0, 0, 200);
inline const cv::Scalar kPanel(238, 238, 238);

inline const cv::Scalar kPlanPath(200, 200, 200);
inline const cv::Scalar kFloorFree(170, 230, 170);   // the base's grid: free floor
inline const cv::Scalar kFloorOccupied(40, 40, 40);  // the base's grid: obstacles
inline const cv::Scalar kWaypointPending(150, 150, 150);
inline const cv::Scalar kWaypointDone(60, 170, 60);
inline const cv::Scalar kWaypointCurrent(0, 200, 255);
inline const cv::Scalar kBaseStation(200, 60, 0);

inline const cv::Scalar kLaser(190, 150, 110);
inline const cv::Scalar kLaserUsed(255, 0, 255);
inline const cv::Scalar kTrackerRay(200, 180, 0);

inline const cv::Scalar kBase(205, 90, 20);        // base robot, estimated
inline const cv::Scalar kExplorer(0, 130, 255);    // explorer robot, fused estimate
inline const cv::Scalar kTrackerFix(170, 150, 0);  // explorer pose from the tracker (eq. 1.1)
inline const cv::Scalar kOdometry(60, 60, 210);    // odometry-only track
inline const cv::Scalar kTruth(30, 120, 30);       // ground truth (TRUTH)
inline const cv::Scalar kCapture(150, 0, 150);
inline const cv::Scalar kVisualFix(140, 140, 0);
inline const cv::Scalar kHelix(0, 220, 0);  // helix detection on the base image

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.4;
constexpr int kLineHeight = 14;  // px between text lines

}  // namespace tether::viewer::style
