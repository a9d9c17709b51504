// Suites `session` and `explorer`: a whole simulated mapping session (tether-session with the
// simulator, base, explorer and logger as separate processes), measured from its summary.json.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/sibling_programs.h"
#include "bench/suite_registry.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

struct SessionRun {
  nlohmann::json summary;
  double wall_s = 0.0;
};

SessionRun runSession(const BenchOptions& opt, const std::string& default_world, double speed) {
  const std::string world = opt.world.empty() ? default_world : opt.world;
  const fs::path out =
      fs::temp_directory_path() / ("tether_bench_session_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = programDir() + "/tether-session --world " + world + " --speed " +
                          std::to_string(speed) + " --seed " + std::to_string(opt.seed) +
                          " --profile " + profileName(opt) + " --spacing " +
                          (opt.quick ? "0.5" : "0.4") + " --out " + out.string();
  SessionRun r;
  r.wall_s = runProgram(cmd, "tether-session");
  std::ifstream in(out / "summary.json");
  r.summary = nlohmann::json::parse(in);
  fs::remove_all(out);
  return r;
}

nlohmann::json runSessionSuite(const BenchOptions& opt) {
  const double speed = 50.0;
  const SessionRun r = runSession(opt, "tiny", speed);
  const auto& s = r.summary;
  nlohmann::json out;
  out["world"] = s["world"];
  out["requested_speed"] = speed;
  out["wall_s"] = r.wall_s;
  out["sim_s"] = s["sim_s"];
  out["speed_factor"] = s["sim_s"].get<double>() / r.wall_s;
  out["captures"] = s["captures"];
  out["fused_mean_cm"] = s["capture_error"]["fused_cm"]["mean"];
  out["odometry_mean_cm"] = s["capture_error"]["odometry_cm"]["mean"];
  return out;
}

nlohmann::json runExplorerSuite(const BenchOptions& opt) {
  const SessionRun r = runSession(opt, "tiny", 30.0);
  const auto& e = r.summary["capture_error"];
  nlohmann::json out;
  out["world"] = r.summary["world"];
  out["fused_rms_cm"] = e["fused_cm"]["rms"];
  out["fused_max_cm"] = e["fused_cm"]["max"];
  out["odometry_rms_cm"] = e["odometry_cm"]["rms"];
  out["odometry_max_cm"] = e["odometry_cm"]["max"];
  out["fused_heading_rms_deg"] = e["fused_heading_deg"]["rms"];
  out["captures"] = r.summary["captures"];
  out["tracker_rejected"] = r.summary["tracker"]["fixes_rejected"];
  out["distance_m"] = r.summary["distance_m"];
  return out;
}

const bool registered_session = registerSuite(
    "session", "a whole tiny mapping session: wall and sim time, captures, capture errors",
    runSessionSuite);
const bool registered_explorer = registerSuite(
    "explorer", "explorer pose error against truth at capture times (fused vs odometry)",
    runExplorerSuite);

}  // namespace
}  // namespace tether::bench
