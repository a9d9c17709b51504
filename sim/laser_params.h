#pragma once
// Parameters of the simulated planar laser range finder on the base (paper 1.4.3).

namespace tether::sim {

struct LaserParams {
  int beams = 4096;            // over 360°
  double range_max = 12.0;     // m; farther surfaces give no return
  double range_min = 0.05;     // m; nearer surfaces give no return
  double sigma = 0.003;        // m, Gaussian range noise (the paper saw < 1 cm at any range)
  double rate_hz = 10.0;       // scans per second of simulation time
  double mount_height = 0.35;  // m above the floor: the three-plane target's mid height
  double dropout = 0.0;        // probability that a beam gives no return anyway
};

}  // namespace tether::sim
