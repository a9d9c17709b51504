#pragma once
// The benchmark suites of tether-bench. A suite file defines one function and registers it:
//   static const bool registered = registerSuite("geometry", "ns per ...", runGeometry);
// A suite returns one JSON object; progress goes to stderr.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/sensor_profile.h"
#include "sim/world.h"

namespace tether::bench {

struct BenchOptions {
  bool quick = false;             // fewer repetitions, for smoke runs
  unsigned seed = 1;              // every random choice derives from it; reported
  std::string world;              // for suites that run the simulator (empty: the suite's default)
  std::vector<std::string> args;  // positional arguments after the suite name
  sim::SensorProfile profile = sim::SensorProfile::kRealistic;  // of every simulated sensor
  std::vector<std::string> sensors_off;  // error sources off on top of it (loadBenchWorld)
  int seconds = 0;                       // for suites that run for a time (fuzz: per harness)
};

// A world with the sensor profile of the options applied.
sim::World loadBenchWorld(const std::string& name, const BenchOptions& opt);
// The profile's name, for the command lines of the programs a suite runs ("ideal", ...).
inline std::string profileName(const BenchOptions& opt) {
  return sim::sensorProfileName(opt.profile);
}

using SuiteFn = std::function<nlohmann::json(const BenchOptions&)>;

struct Suite {
  std::string description;
  SuiteFn run;
};

std::map<std::string, Suite>& suites();
bool registerSuite(const std::string& name, const std::string& description, SuiteFn fn);

}  // namespace tether::bench
