// Suite `fuzz [--seconds S]`: every libFuzzer harness of tests/fuzz run for S seconds (default
// 60) by scripts/fuzz, which builds them with clang in build-fuzz/. Reports, per harness, the
// inputs executed and the crashes found (0 or 1: a harness stops at its first crash, whose input
// scripts/fuzz keeps). Needs clang and its libFuzzer runtime (scripts/setup installs them).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "bench/suite_registry.h"
#include "common/shell_quote.h"

namespace tether::bench {
namespace {

nlohmann::json runFuzz(const BenchOptions& opt) {
  const int seconds = opt.seconds > 0 ? opt.seconds : 60;
  const char* tmp = std::getenv("TMPDIR");
  const std::string summary = std::string(tmp && *tmp ? tmp : "/tmp") + "/tether-bench-fuzz-" +
                              std::to_string(getpid()) + ".txt";
  const std::string script = std::string(TETHER_SOURCE_DIR) + "/scripts/fuzz";
  // scripts/fuzz prints its table and the build on stdout: to stderr, the JSON owns stdout.
  const std::string command = common::shellQuote(script) + " " + std::to_string(seconds) +
                              " --summary " + common::shellQuote(summary) + " 1>&2";
  std::cerr << "fuzz: " << command << "\n";
  const int status = std::system(command.c_str());
  // A crash makes scripts/fuzz exit 1 after running every harness: still a result to report.
  std::ifstream in(summary);
  nlohmann::json harnesses = nlohmann::json::array();
  int64_t total_execs = 0;
  int total_crashes = 0;
  std::string name;
  int64_t execs = 0;
  int crashes = 0, secs = 0;
  while (in >> name >> execs >> crashes >> secs) {
    harnesses.push_back(
        {{"name", name}, {"execs", execs}, {"crashes", crashes}, {"seconds", secs}});
    total_execs += execs;
    total_crashes += crashes;
  }
  std::remove(summary.c_str());
  if (harnesses.empty()) {
    throw std::runtime_error("scripts/fuzz ran no harness (exit status " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                             "): is clang with libFuzzer installed (scripts/setup)?");
  }
  nlohmann::json out;
  out["seconds_per_harness"] = seconds;
  out["harnesses"] = harnesses;
  out["total_execs"] = total_execs;
  out["total_crashes"] = total_crashes;
  out["sanitizers"] = "address,undefined";
  out["profile"] = "none";  // no simulated sensor involved
  return out;
}

const bool registered = registerSuite(
    "fuzz", "execs and crashes of every tests/fuzz harness, --seconds S each (default 60)",
    runFuzz);

}  // namespace
}  // namespace tether::bench
