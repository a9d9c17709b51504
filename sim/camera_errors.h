#pragma once
// What makes a simulated camera imperfect: every error source of one camera, its world-file
// keys (under `explorer_camera:` / `base_camera:`, docs/WORLD_FORMAT.md) and the sensor
// profiles' magnitudes. All zero is the exact pinhole of camera_model.h (profile `ideal`).
// The magnitudes of `realistic` and where each comes from: docs/WORLD_FORMAT.md.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/sensor_profile.h"

namespace tether::common {
class ParamReader;
}

namespace tether::sim {

struct World;

// OpenCV's lens model (the "plumb bob": radial k1, k2, k3 and tangential p1, p2) acting on
// normalized image coordinates: the same coefficients a calibration with cv::calibrateCamera
// reports.
struct LensDistortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool any() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0 || k3 != 0.0; }
};

// The camera's true mount minus its nominal one, in the robot's frame (x forward, y left, z up).
// The simulator renders with the true mount; the robot software only knows the nominal one.
struct MountError {
  double x = 0.0, y = 0.0, z = 0.0;           // m
  double yaw = 0.0, pitch = 0.0, roll = 0.0;  // rad: left, up, left side up
  bool any() const {
    return x != 0.0 || y != 0.0 || z != 0.0 || yaw != 0.0 || pitch != 0.0 || roll != 0.0;
  }
};

// The robot rocking on an uneven floor: the floor's slope (a fixed smooth surface, the same
// every time the robot stands at a place) plus a tilt drawn per image (casters, stopping).
struct FloorRocking {
  double floor_tilt = 0.0;    // rad, RMS slope of the floor along any direction
  double wavelength_m = 1.2;  // m, typical wavelength of the floor's undulation
  double per_image = 0.0;     // rad, RMS of the pitch and of the roll drawn per image
  int seed = 1;               // of the floor's shape (a property of the building, not the run)
  bool any() const { return floor_tilt != 0.0 || per_image != 0.0; }
};

// Automatic exposure, converged on the view: a centre-weighted mean of the image is driven to
// `target`, in steps of `step_ev` stops, within the gain range.
struct AutoExposure {
  bool enabled = false;
  double target = 118.0;       // grey levels
  double step_ev = 1.0 / 3.0;  // exposure increments (stops); 0: continuous
  double min_gain = 0.25, max_gain = 4.0;
};

enum class CameraErrorSource {
  kDistortion,      // key distortion: {k1, k2, p1, p2, k3}
  kPrincipalPoint,  // key principal_point_offset_px: [du, dv]
  kVignetting,      // key vignetting
  kExposure,        // key auto_exposure: {...}
  kJpeg,            // key jpeg_quality
  kMount,           // key mount_error: {...}
  kRocking,         // key rocking: {...}
  kRollingShutter,  // key rolling_shutter_s
};

struct CameraErrors {
  LensDistortion distortion;
  Eigen::Vector2d principal_offset_px = Eigen::Vector2d::Zero();  // true minus nominal (px)
  double vignetting = 0.0;  // how much darker the image corners are than the centre (fraction)
  AutoExposure exposure;
  int jpeg_quality = 0;  // 1..100: the camera delivers JPEG of this quality; 0: lossless
  MountError mount;
  FloorRocking rocking;
  double rolling_shutter_s = 0.0;  // s from the top row's exposure to the bottom row's; 0: global
  // Sources the world file configured (bit 1 << source): a profile leaves them as the file says.
  uint32_t configured = 0;

  bool any() const;
  bool isConfigured(CameraErrorSource s) const { return (configured >> static_cast<int>(s)) & 1u; }
};

// Every source, in the order above; its name is its world-file key.
const std::vector<CameraErrorSource>& cameraErrorSources();
const char* cameraErrorSourceName(CameraErrorSource source);
// Throws std::invalid_argument naming the text and the known names.
CameraErrorSource cameraErrorSourceFromName(const std::string& name);
void turnOff(CameraErrors& errors, CameraErrorSource source);

// The error keys of one camera mapping (the caller reads the geometry keys and finishes).
void readCameraErrors(common::ParamReader& r, CameraErrors& errors);

// The `realistic` magnitudes for a camera of this resolution (sources: docs/WORLD_FORMAT.md).
CameraErrors realisticCameraErrors(int width, int height);
// Sets both cameras' error sources for the profile, except those the world file configured:
// ideal turns them off, realistic sets realisticCameraErrors.
void applyCameraProfile(World& world, SensorProfile profile);

}  // namespace tether::sim
