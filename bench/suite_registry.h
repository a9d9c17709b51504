#pragma once
// The benchmark suites of tether-bench. A suite file defines one function and registers it:
//   static const bool registered = registerSuite("geometry", "ns per ...", runGeometry);
// A suite returns one JSON object; progress goes to stderr.

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tether::bench {

struct BenchOptions {
  bool quick = false;              // fewer repetitions, for smoke runs
  unsigned seed = 1;               // every random choice derives from it; reported
  std::string world;               // for suites that run the simulator (empty: the suite's default)
  std::vector<std::string> args;   // positional arguments after the suite name
};

using SuiteFn = std::function<nlohmann::json(const BenchOptions&)>;

struct Suite {
  std::string description;
  SuiteFn run;
};

std::map<std::string, Suite>& suites();
bool registerSuite(const std::string& name, const std::string& description, SuiteFn fn);

}  // namespace tether::bench
