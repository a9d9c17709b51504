#pragma once
// The explorer's property sensor: a noisy reading of a scalar field (scalar_field.h) at the
// explorer's true position, taken at the field's rate, as a real sensor driver would publish it.

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "sim/scalar_field.h"

namespace tether::sim {

struct PropertyReading {
  int64_t utime = 0;
  double value = 0.0;
  double sigma = 0.0;  // the sensor's stated noise
};

class PropertySensor {
 public:
  // The first reading is due at start_utime.
  PropertySensor(const ScalarField& field, uint64_t seed, int64_t start_utime);

  // True when a reading is due at `utime`; read() takes it and schedules the next.
  bool due(int64_t utime) const { return utime >= next_utime_; }
  PropertyReading read(const Eigen::Vector2d& true_position, int64_t utime);
  const ScalarField& field() const { return field_; }

 private:
  ScalarField field_;
  std::mt19937_64 rng_;
  int64_t period_us_;
  int64_t next_utime_;
};

}  // namespace tether::sim
