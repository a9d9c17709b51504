// Suite `logs`: what a session's record costs. The demo's session (scripts/demo's settings) at
// 10x, 30x and 60x simulated speed: the log's size, its bytes per simulated second by channel,
// what the logger dropped at each speed, and tether-log info's speed on the log.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/sibling_programs.h"
#include "bench/suite_registry.h"
#include "logtool/log_summary.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

struct LoggedSession {
  nlohmann::json summary;
  logtool::LogSummary log;  // after the launcher's repair (which appends missed captures)
  double info_s = 0.0;      // tether-log info's pass over the log, wall clock
  double info_cpu_s = 0.0;  // and processor time (a loaded host stretches the wall clock)
  double load = 0.0;        // the host's load average over the last minute, after the session
};

LoggedSession runLoggedSession(const BenchOptions& opt, double speed) {
  const std::string world = opt.world.empty() ? "tiny" : opt.world;
  const fs::path out =
      fs::temp_directory_path() / ("tether_bench_logs_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // scripts/demo's session; --quick a coarser one.
  const std::string cmd = programDir() + "/tether-session --world " + world + " --speed " +
                          std::to_string(speed) + " --seed " + std::to_string(opt.seed) +
                          " --profile " + profileName(opt) + " --headings 4 --spacing " +
                          (opt.quick ? "0.4" : "0.2") + " --out " + out.string();
  runProgram(cmd, "tether-session");
  LoggedSession r;
  std::ifstream in(out / "summary.json");
  r.summary = nlohmann::json::parse(in);
  double load[1] = {0.0};
  if (::getloadavg(load, 1) == 1) r.load = load[0];
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  r.log = logtool::summarizeLog((out / "session.lcmlog").string());
  r.info_cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  r.info_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove_all(out);
  return r;
}

const logtool::ChannelSummary* channel(const logtool::LogSummary& s, const std::string& name) {
  for (const auto& c : s.channels)
    if (c.name == name) return &c;
  return nullptr;
}

// What the logger lost: captures the launcher had to append, and laser scans (the simulator
// sends one every 0.1 s of simulated time, so the log should hold sim_s * 10).
nlohmann::json drops(const LoggedSession& r) {
  const double sim_s = r.summary.at("sim_s").get<double>();
  const auto* laser = channel(r.log, "BASE_LASER");
  const int64_t expected = static_cast<int64_t>(sim_s * 10.0);
  const int64_t logged = laser ? laser->events : 0;
  return {{"captures_missing_before_repair",
           r.summary.value("captures_missing_from_log_before_repair", -1)},
          {"captures", r.summary.value("captures", -1)},
          {"laser_scans_expected", expected},
          {"laser_scans_logged", logged},
          {"laser_scans_lost", std::max<int64_t>(0, expected - logged)},
          {"host_load_1min", r.load}};
}

nlohmann::json runLogsSuite(const BenchOptions& opt) {
  nlohmann::json out;
  out["world"] = opt.world.empty() ? "tiny" : opt.world;
  out["settings"] =
      opt.quick ? "spacing 0.4, 4 headings (--quick)"
                : "scripts/demo's: spacing 0.2, 4 headings, seed " + std::to_string(opt.seed);
  out["logger_drops"] = nlohmann::json::object();
  for (const double speed : {30.0, 10.0, 60.0}) {
    const LoggedSession r = runLoggedSession(opt, speed);
    const std::string key = std::to_string(static_cast<int>(speed)) + "x";
    out["logger_drops"][key] = drops(r);
    if (speed != 30.0) continue;
    // The demo runs at 30x: its log, and what each channel costs.
    const double sim_s = r.summary.at("sim_s").get<double>();
    out["sim_s"] = sim_s;
    out["demo_log_mb"] = 1e-6 * static_cast<double>(r.log.file_bytes);
    nlohmann::json per = nlohmann::json::object();
    for (const auto& c : r.log.channels) per[c.name] = static_cast<double>(c.bytes) / sim_s;
    out["bytes_per_sim_s"] = per;
    out["bytes_per_sim_s_total"] = static_cast<double>(r.log.file_bytes) / sim_s;
    out["info_s"] = r.info_s;
    out["info_s_per_gb"] = r.info_s / (1e-9 * static_cast<double>(r.log.file_bytes));
    out["info_cpu_s_per_gb"] = r.info_cpu_s / (1e-9 * static_cast<double>(r.log.file_bytes));
    out["info_note"] = "tether-log info's pass over the 30x log, read from the page cache";
  }
  out["lab_log_mb"] = nullptr;
  out["lab_log_note"] =
      "not measured: a lab session runs several times the demo's simulated time (issue 26: 1.6 GB "
      "against the demo's 297 MB before), too long for a bench run on 2 cores; "
      "bytes_per_sim_s_total times a lab session's sim_s estimates it";
  return out;
}

const bool registered = registerSuite(
    "logs",
    "a session's record: the demo's log size, bytes per simulated second by channel, logger "
    "drops at 10x/30x/60x, tether-log info s per GB",
    runLogsSuite);

}  // namespace
}  // namespace tether::bench
