#include "sim/scalar_field.h"

#include <cctype>
#include <cmath>

namespace tether::sim {

double fieldValue(const ScalarField& f, const Eigen::Vector2d& p) {
  double v = f.background + f.gradient.dot(p);
  for (const auto& s : f.sources) {
    v += s.amplitude * std::exp(-(p - s.position).squaredNorm() / (2.0 * s.sigma * s.sigma));
  }
  return v;
}

Eigen::Vector2d fieldGradient(const ScalarField& f, const Eigen::Vector2d& p) {
  Eigen::Vector2d g = f.gradient;
  for (const auto& s : f.sources) {
    const double s2 = s.sigma * s.sigma;
    const Eigen::Vector2d d = p - s.position;
    g -= s.amplitude * std::exp(-d.squaredNorm() / (2.0 * s2)) / s2 * d;
  }
  return g;
}

namespace {

Eigen::Vector2d readVector(common::ParamReader& r, const std::string& key, bool required,
                           const std::string& what) {
  if (!r.has(key)) {
    if (required) r.fail(key, "is required but missing (expected " + what + ")");
    return Eigen::Vector2d::Zero();
  }
  std::vector<double> v;
  r.read(key, v);
  if (v.size() != 2) {
    r.fail(key, "must be " + what + ", got " + std::to_string(v.size()) + " numbers");
  }
  if (!std::isfinite(v[0]) || !std::isfinite(v[1])) r.fail(key, "must hold finite numbers");
  return {v[0], v[1]};
}

// A name goes into messages and file names: letters, digits and underscores only.
bool plainName(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (const char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  }
  return true;
}

}  // namespace

ScalarField readScalarField(common::ParamReader& r) {
  constexpr double kBig = 1e9;  // message_validation's bound on any magnitude
  ScalarField f;
  r.require("name", f.name);
  if (!plainName(f.name)) {
    r.fail("name", "'" + f.name + "' must be 1 to 64 letters, digits or underscores");
  }
  r.read("units", f.units);
  if (f.units.size() > 32) r.fail("units", "'" + f.units + "' is longer than 32 characters");
  r.read("background", f.background, -kBig, kBig);
  f.gradient = readVector(r, "gradient", false, "[d/dx, d/dy] in units per metre");
  for (common::ParamReader* e : r.list("sources")) {
    GaussianSource s;
    s.position = readVector(*e, "position", true, "[x, y] in metres");
    e->require("amplitude", s.amplitude, -kBig, kBig);
    e->require("sigma", s.sigma, 0.01, 1000.0);
    f.sources.push_back(s);
  }
  common::ParamReader& sensor = r.child("sensor");
  sensor.read("noise_sigma", f.noise_sigma, 0.0, kBig);
  sensor.read("rate_hz", f.rate_hz, 0.01, 100.0);
  return f;
}

}  // namespace tether::sim
