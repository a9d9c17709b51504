#pragma once
// Sensor profiles of the simulator: how imperfect its stand-in drivers are.
//   ideal      the sensors as exact as the geometry tests need (today's noise only);
//   realistic  every error source on, at the magnitudes of named real devices or published
//              measurements (laser_params.cpp and sensor_timing.h give their sources).
// Every figure a report or benchmark gives names the profile it was measured with.

#include <string>
#include <vector>

namespace tether::sim {

struct World;

enum class SensorProfile { kIdeal, kRealistic };

// "ideal" or "realistic"; throws std::invalid_argument naming the text otherwise.
SensorProfile sensorProfileFromName(const std::string& name);
const char* sensorProfileName(SensorProfile profile);

// Sets every error source of the world's simulated sensors for the profile: ideal gives exactly
// the plain sensors (laser: exact cast plus LaserParams::sigma; messages stamped with simulation
// time and published at once); realistic switches on the laser's error sources (magnitudes from
// the world's `laser.realistic` block, by default the AccuRange 4000's) and the drivers' timing
// and clocks (`timing`). Applying it again with the other profile undoes it.
void applySensorProfile(World& world, SensorProfile profile);

// The error sources that can be switched off one at a time on top of a profile, by name:
// "laser" (all of the laser's), "timing" (drivers' latency and clocks) and each camera source
// by its world-file key (camera_errors.h), for both cameras.
std::vector<std::string> errorSourceNames();
// Switches the named sources off (after applySensorProfile). Throws std::invalid_argument
// naming the unknown name and the known ones.
void switchOffErrorSources(World& world, const std::vector<std::string>& names);

}  // namespace tether::sim
