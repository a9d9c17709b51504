#pragma once
// A spatially varying scalar property of the floor (radiation, temperature, signal strength):
// a background, an optional linear gradient and Gaussian sources, declared under `fields:` in a
// world file (docs/WORLD_FORMAT.md). The explorer's property sensor reads it with noise
// (property_sensor.h); evaluation compares maps against fieldValue.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/param_reader.h"

namespace tether::sim {

// amplitude * exp(-|p - position|^2 / (2 sigma^2)).
struct GaussianSource {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  double amplitude = 0.0;                              // field units (negative: a sink)
  double sigma = 0.5;                                  // m
};

struct ScalarField {
  std::string name;   // e.g. radiation_uSv_h
  std::string units;  // e.g. uSv/h
  double background = 0.0;
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();  // units per metre, from the world origin
  std::vector<GaussianSource> sources;
  // The sensor the explorer carries for it.
  double noise_sigma = 0.0;  // field units, Gaussian, independent per reading
  double rate_hz = 2.0;      // readings per simulation second
};

// The true value at p.
double fieldValue(const ScalarField& f, const Eigen::Vector2d& p);
// Its gradient at p (units per metre).
Eigen::Vector2d fieldGradient(const ScalarField& f, const Eigen::Vector2d& p);

// One entry of `fields:`; throws common::ParamError naming the file, key and value.
ScalarField readScalarField(common::ParamReader& r);

}  // namespace tether::sim
