#include "sim/property_sensor.h"

#include <algorithm>
#include <cmath>

namespace tether::sim {

PropertySensor::PropertySensor(const ScalarField& field, uint64_t seed, int64_t start_utime)
    : field_(field),
      rng_(seed),
      period_us_(std::max<int64_t>(1, std::llround(1e6 / field.rate_hz))),
      next_utime_(start_utime) {}

PropertyReading PropertySensor::read(const Eigen::Vector2d& true_position, int64_t utime) {
  PropertyReading r;
  r.utime = utime;
  r.sigma = field_.noise_sigma;
  r.value = fieldValue(field_, true_position);
  if (field_.noise_sigma > 0) r.value += std::normal_distribution<double>(0.0, r.sigma)(rng_);
  // On the schedule, not from `utime`: a late step does not slow the rate down.
  while (next_utime_ <= utime) next_utime_ += period_us_;
  return r;
}

}  // namespace tether::sim
