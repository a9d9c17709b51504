#pragma once
// When the simulated drivers stamp and publish their messages, and what the two robots' clocks
// read. A real driver receives a measurement some milliseconds after it was taken, stamps it
// with its host's clock at arrival minus the driver's nominal latency, and publishes it then:
// so a message arrives `latency` (± jitter) after the measurement and its stamp is off by the
// jitter. The base's clock is the reference; the explorer's differs from it by a residual
// offset when the clocks are synchronised (chrony), else by an offset and a drift.
// sim/README.md says how the system copes, docs/DRIVERS.md what real clocks must meet.
// Disabled (the ideal profile): every message is stamped with simulation time and published at
// once.

#include <cstdint>
#include <random>

namespace tether::common {
class ParamReader;
}

namespace tether::sim {

struct StreamTiming {
  double latency = 0.0;  // s, mean delay from measurement to publication
  double jitter = 0.0;   // s, standard deviation of that delay (and so of the stamp's error)
};

struct SensorTiming {
  bool enabled = false;                 // set by applySensorProfile
  StreamTiming laser{0.020, 0.002};     // a Hokuyo's urg_node time calibration reports ~21 ms
  StreamTiming odometry{0.010, 0.002};  // assumed
  StreamTiming camera{0.060, 0.010};    // assumed
  bool synchronised = true;             // the robots' clocks are kept together (e.g. by chrony)
  // s, std of the explorer clock's residual offset when they are (chrony's documentation: on a
  // LAN, accuracy is typically in tens of microseconds)
  double sync_error = 50e-6;
  double free_offset = 0.35;     // s, the explorer clock's offset when they are not
  double free_drift_ppm = 20.0;  // and its drift (a free-running PC crystal)
};

// Reads a world's `timing:` mapping (keys in sim/worlds/README.md).
void readSensorTiming(common::ParamReader& r, SensorTiming& t);

enum class Stream { kBaseLaser, kBaseOdometry, kBaseCamera, kExplorerOdometry, kExplorerCamera };

struct Delivery {
  int64_t stamp = 0;          // us, the message's utime (its robot's clock)
  int64_t publish_utime = 0;  // us of simulation time at which it goes on the bus
};

class DriverTiming {
 public:
  // start_utime: simulation time at which the explorer clock's drift starts counting.
  DriverTiming(const SensorTiming& timing, uint64_t seed, int64_t start_utime);

  // A message of `stream` measured at simulation time `measured_utime` (its stamp's time) and
  // complete at `complete_utime` (a scan's last beam; default: the same), when its delay
  // starts. Messages of one stream are published in order (a driver's queue is first in, first
  // out).
  Delivery deliver(Stream stream, int64_t measured_utime, int64_t complete_utime = -1);
  // The clock of the robot that owns `stream` at simulation time `utime`.
  int64_t clock(Stream stream, int64_t utime) const;
  // The explorer clock's offset against the base's at simulation time `utime` (s).
  double explorerClockOffset(int64_t utime) const;
  const SensorTiming& timing() const { return t_; }

 private:
  SensorTiming t_;
  int64_t start_utime_;
  double explorer_offset_ = 0.0, explorer_drift_ = 0.0;  // s, dimensionless
  std::mt19937_64 rng_;
  int64_t last_publish_[5] = {0, 0, 0, 0, 0};
};

}  // namespace tether::sim
