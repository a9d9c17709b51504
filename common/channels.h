#pragma once
// Channel names of DESIGN.md. Processes prepend their --prefix (LcmNode::channel).

namespace tether::common::channels {

constexpr const char* kTruth = "TRUTH";
constexpr const char* kBaseLaser = "BASE_LASER";
constexpr const char* kBaseCamera = "BASE_CAMERA";
constexpr const char* kExplorerCamera = "EXPLORER_CAMERA";
constexpr const char* kBaseOdom = "BASE_ODOM";
constexpr const char* kExplorerOdom = "EXPLORER_ODOM";
constexpr const char* kBaseCmd = "BASE_CMD";
constexpr const char* kExplorerCmd = "EXPLORER_CMD";
constexpr const char* kCameraRequest = "CAMERA_REQUEST";
constexpr const char* kTracker = "TRACKER";
constexpr const char* kExplorerPose = "EXPLORER_POSE";
constexpr const char* kCapture = "CAPTURE";
constexpr const char* kPlan = "PLAN";
constexpr const char* kStatus = "STATUS";
constexpr const char* kVisualFix = "VISUAL_FIX";
constexpr const char* kFloorMap = "FLOOR_MAP";
constexpr const char* kRelocation = "RELOCATION";
constexpr const char* kProperty = "PROPERTY";

}  // namespace tether::common::channels
