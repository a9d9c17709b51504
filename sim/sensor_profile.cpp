#include "sim/sensor_profile.h"

#include <stdexcept>

#include "sim/camera_errors.h"
#include "sim/world.h"

namespace tether::sim {

SensorProfile sensorProfileFromName(const std::string& name) {
  if (name == "ideal") return SensorProfile::kIdeal;
  if (name == "realistic") return SensorProfile::kRealistic;
  throw std::invalid_argument("sensor profile '" + name + "': expected 'ideal' or 'realistic'");
}

const char* sensorProfileName(SensorProfile profile) {
  return profile == SensorProfile::kIdeal ? "ideal" : "realistic";
}

void applySensorProfile(World& world, SensorProfile profile) {
  const bool realistic = profile == SensorProfile::kRealistic;
  world.laser.errors.enabled = realistic;
  world.timing.enabled = realistic;
  applyCameraProfile(world, profile);
}

std::vector<std::string> errorSourceNames() {
  std::vector<std::string> names = {"laser", "timing"};
  for (CameraErrorSource c : cameraErrorSources()) names.push_back(cameraErrorSourceName(c));
  return names;
}

void switchOffErrorSources(World& world, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (name == "laser") {
      world.laser.errors.enabled = false;
    } else if (name == "timing") {
      world.timing.enabled = false;
    } else {
      try {
        const CameraErrorSource c = cameraErrorSourceFromName(name);
        turnOff(world.explorer_camera.errors, c);
        turnOff(world.base_camera.errors, c);
      } catch (const std::invalid_argument&) {
        std::string known;
        for (const auto& n : errorSourceNames()) known += (known.empty() ? "" : ", ") + n;
        throw std::invalid_argument("error source '" + name + "': expected one of " + known);
      }
    }
  }
}

}  // namespace tether::sim
