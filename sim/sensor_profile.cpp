#include "sim/sensor_profile.h"

#include "sim/camera_errors.h"
#include "sim/world.h"

#include <stdexcept>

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

}  // namespace tether::sim
