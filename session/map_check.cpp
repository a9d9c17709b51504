#include "session/map_check.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "landmarks/camera_info.h"
#include "landmarks/map_file.h"

namespace tether::session {

landmarks::LandmarkMap loadMapForWorld(const std::string& map_file, const sim::World& world) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(map_file, ec)) {
    throw std::runtime_error("map file '" + map_file +
                             "' does not exist (learn one with tether-learn)");
  }
  landmarks::LandmarkMap map;
  try {
    map = landmarks::loadMap(map_file);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("cannot load the map: ") + e.what());
  }
  const sim::CameraModel& cam = world.explorer_camera;
  // A map learned from undistorted images holds the undistorted pinhole; the camera it was
  // learned from is its calibration's.
  landmarks::CameraInfo mc = map.camera;
  if (map.calibration) {
    mc.width = map.calibration->width;
    mc.height = map.calibration->height;
    mc.fx = map.calibration->intrinsics.fx;
  }
  std::ostringstream why;
  if (mc.width != cam.width || mc.height != cam.height) {
    why << "its camera is " << mc.width << "x" << mc.height << " px, the explorer camera of world '"
        << world.name << "' is " << cam.width << "x" << cam.height << " px";
  } else {
    // Same size, other lens: the landmark models would sit at the wrong image positions. The
    // learner and the simulator derive fx from the same field of view, so 1% is a real mismatch.
    const double fx = landmarks::CameraInfo::fromHfov(cam.width, cam.height, cam.hfov).fx;
    if (std::abs(mc.fx - fx) > 0.01 * fx) {
      why << "its camera has a focal length of " << mc.fx << " px, the explorer camera of world '"
          << world.name << "' has " << fx << " px";
    }
  }
  if (!why.str().empty()) {
    throw std::runtime_error("map file '" + map_file + "' does not fit: " + why.str());
  }
  if (map.landmarkCount() == 0)
    throw std::runtime_error("map file '" + map_file + "' holds no landmarks");
  return map;
}

}  // namespace tether::session
