#pragma once
// Parameters of the simulated planar laser range finder on the base (paper 1.4.3): its beam
// layout, the plain noise of the `ideal` profile, and the error sources of the `realistic`
// profile (laserDevicePreset in laser_params.cpp gives each magnitude and where it comes from).

#include <cstdint>
#include <string>
#include <vector>

#include "common/angle.h"

namespace tether::common {
class ParamReader;
}

namespace tether::sim {

// The realistic laser's error sources. A zero magnitude (or false) switches one off; the
// `enabled` switch (set by applySensorProfile) turns them all on or off together.
struct LaserErrorParams {
  bool enabled = false;                  // false: the ideal laser (exact cast + LaserParams::sigma)
  std::string device = "accurange4000";  // the preset the magnitudes below started from
  // Range bias, fixed for one scanner: an offset common to all beams and one per beam.
  double bias_sigma = 0.0;       // m
  double beam_bias_sigma = 0.0;  // m
  uint64_t bias_seed = 1;        // draws this scanner's biases (the same in every scan)
  // Range noise sqrt(noise_sigma² + (noise_per_m r)²) / cos(incidence)^incidence_exponent.
  double noise_sigma = 0.0;         // m
  double noise_per_m = 0.0;         // m per m of range
  double incidence_exponent = 0.0;  // a weaker echo at oblique incidence is noisier
  // Beam footprint: exit_diameter + divergence * r wide. Surfaces in one footprint whose ranges
  // lie within echo_separation of each other return one echo at their energy-weighted range (a
  // mixed pixel where it straddles an edge); farther apart, the first echo carrying at least
  // echo_threshold of the footprint is measured, and none may (no return).
  double divergence = 0.0;       // rad, full angle
  double exit_diameter = 0.0;    // m
  double echo_separation = 0.0;  // m
  double echo_threshold = 0.3;   // fraction of the footprint
  double angular_jitter = 0.0;   // rad, std of a beam's true angle about its nominal one
  bool scan_skew = false;        // beams taken in turn over 1 / rate_hz while things move
  double dropout = 0.0;          // probability that a beam returns nothing anyway
  double spurious = 0.0;         // probability of a return at a random range in front
  double resolution = 0.0;       // m, output step (ranges are rounded to it)
};

// The error magnitudes of a named device (sources in laser_params.cpp): "accurange4000" (the
// paper's Acuity AccuRange 4000 LineScanner) or "sick_lms1xx" (SICK LMS111/LMS151). Throws
// std::invalid_argument naming the device otherwise. `enabled` is left false.
LaserErrorParams laserDevicePreset(const std::string& device);
std::vector<std::string> laserDeviceNames();

struct LaserParams {
  int beams = 4096;              // over the field of view
  double fov = 2 * common::kPi;  // rad; a full turn, or a sector centred on the heading
  double range_max = 12.0;       // m; farther surfaces give no return
  double range_min = 0.05;       // m; nearer surfaces give no return
  double sigma = 0.003;          // m, Gaussian range noise of the ideal profile
  double rate_hz = 10.0;         // scans per second of simulation time
  double mount_height = 0.35;    // m above the floor: the three-plane target's mid height
  double dropout = 0.0;          // probability that a beam gives no return (ideal profile)
  // The realistic profile's error sources (off until applySensorProfile switches them on).
  LaserErrorParams errors = laserDevicePreset("accurange4000");
};

// The error sources by name, for switching one off at a time: range_bias, range_noise,
// footprint (beam divergence and with it mixed pixels), angular_jitter, scan_skew, dropouts,
// spurious_returns, resolution.
std::vector<std::string> laserErrorSourceNames();
// Switches the named source off; throws std::invalid_argument naming it if unknown.
void switchOffLaserErrorSource(LaserErrorParams& e, const std::string& source);

// Reads a world's `laser:` mapping (keys in docs/WORLD_FORMAT.md), errors naming key and value.
void readLaserParams(common::ParamReader& r, LaserParams& l);

}  // namespace tether::sim
