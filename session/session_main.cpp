// tether-session: one command from a world to a recorded, reported two-robot mapping session.
// Starts lcm-logger, tether-sim, tether-base and tether-explorer on an LCM URL of its own, shows
// progress from STATUS, ends every child cleanly when the plan is done (or on Ctrl-C, keeping
// what was captured), then writes summary.json and plots into the session directory.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "common/channels.h"
#include "common/lcm_node.h"
#include "common/shutdown_signal.h"
#include "session/child_process.h"
#include "session/session_report.h"
#include "sim/world.h"
#include "tether/status_t.hpp"

namespace fs = std::filesystem;
using tether::session::ChildProcess;

namespace {

std::string programDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  std::ostringstream os;
  const int m = static_cast<int>(s) / 60;
  if (m > 0) os << m << "m";
  os << static_cast<int>(s) % 60 << "s";
  return os.str();
}

struct Progress {
  int done = 0, total = 0;
  int64_t captures = 0;
  std::string explorer_state = "starting", base_state = "starting";
  int64_t sim_utime = 0, first_sim_utime = 0;
  bool finished = false;
  std::chrono::steady_clock::time_point last_explorer_status = std::chrono::steady_clock::now();
};

int64_t counter(const tether::status_t& m, const std::string& name) {
  for (int i = 0; i < m.num_counters; ++i)
    if (m.counter_names[i] == name) return m.counter_values[i];
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tether-session: run a simulated two-robot mapping session end to end"};
  std::string world_name = "tiny", tracker = "laser", out_dir;
  double spacing = 0.4, speed = 20.0, stall_s = 60.0, max_sim_s = 0.0;
  int headings = 1;
  unsigned seed = 1;
  bool force = false, view = false, report_only = false;
  app.add_option("--world", world_name, "World name (sim/worlds/NAME.yaml) or path")
      ->capture_default_str();
  app.add_option("--spacing", spacing, "Seed-spreader lane and waypoint spacing, m")
      ->check(CLI::Range(0.05, 5.0))->capture_default_str();
  app.add_option("--headings", headings, "Capture headings per waypoint: 1 or 4")
      ->check(CLI::IsMember({1, 4}))->capture_default_str();
  app.add_option("--tracker", tracker, "Robot tracker: laser, helix or both")
      ->check(CLI::IsMember({"laser", "helix", "both"}))->capture_default_str();
  app.add_option("--speed", speed, "Simulation time per wall time")
      ->check(CLI::Range(0.1, 1000.0))->capture_default_str();
  app.add_option("--seed", seed, "Random seed of the simulator")->capture_default_str();
  app.add_option("--out", out_dir, "Session directory, e.g. runs/NAME")->required();
  app.add_flag("--force", force, "Write into an existing session directory (its log is replaced)");
  app.add_flag("--view", view, "Also start tether-view on the session");
  app.add_flag("--report-only", report_only,
               "Only (re)write the report of the existing session in --out from its log");
  app.add_option("--max-sim-s", max_sim_s,
                 "End the session after this much simulation time, keeping what it has (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stall-timeout", stall_s, "Wall seconds without explorer progress before giving up")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  // Everything that can be wrong with the input is checked before anything starts.
  tether::sim::World world;
  try {
    world = tether::sim::loadWorld(world_name);
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 2;
  }
  if (report_only) {
    try {
      std::cerr << "tether-session: " << tether::session::writeSessionReport(out_dir, world, "report only") << "\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 1;
    }
  }
  if (fs::exists(out_dir) && !force) {
    std::cerr << "tether-session: output directory '" << out_dir
              << "' exists (use --force to write into it)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "logs", ec);
  if (ec || access(out_dir.c_str(), W_OK) != 0) {
    std::cerr << "tether-session: cannot write to output directory '" << out_dir << "'\n";
    return 2;
  }
  const std::string bin = programDir();
  const std::string log_path = (fs::path(out_dir) / "session.lcmlog").string();
  fs::remove(log_path, ec);

  const int port = tether::session::pickFreeUdpPort();
  const std::string url = "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
  std::cerr << "tether-session: world " << world.name << ", spacing " << spacing << " m, "
            << headings << " heading(s), tracker " << tracker << ", speed x" << speed
            << ", seed " << seed << "\n  LCM " << url << "\n  session " << out_dir << "\n";

  tether::common::installShutdownHandlers();
  tether::common::LcmNode node(url, "");
  Progress prog;
  node.subscribe<tether::status_t>(
      tether::common::channels::kStatus, [&](const tether::status_t& m, const std::string&) {
        prog.sim_utime = std::max(prog.sim_utime, m.utime);
        if (prog.first_sim_utime == 0) prog.first_sim_utime = m.utime;
        if (m.process == "explorer") {
          const int64_t captures = std::max<int64_t>(0, counter(m, "captures"));
          if (m.done != prog.done || captures != prog.captures)
            prog.last_explorer_status = std::chrono::steady_clock::now();
          prog.done = m.done;
          prog.total = m.total;
          prog.explorer_state = m.state;
          prog.captures = std::max<int64_t>(prog.captures, captures);
          if (m.state == "done") prog.finished = true;
        } else if (m.process == "base") {
          prog.base_state = m.state;
        }
      });

  const std::string logs = (fs::path(out_dir) / "logs").string();
  std::vector<std::unique_ptr<ChildProcess>> children;
  int rc = 0;
  std::string stop_reason;
  try {
    auto start = [&](const std::string& name, std::vector<std::string> args) {
      children.push_back(std::make_unique<ChildProcess>(name, std::move(args), logs + "/" + name + ".log"));
    };
    // The logger gets the large receive buffer too: it records every image.
    start("lcm-logger", {"lcm-logger", "--lcm-url=" + tether::common::resolveLcmUrl(url), "--flush-interval=200", "-f", log_path});
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the logger sees everything
    const std::string seed_s = std::to_string(seed);
    start("tether-sim", {bin + "/tether-sim", "--world", world_name, "--speed", std::to_string(speed),
                         "--seed", seed_s, "--lcm-url", url});
    start("tether-base", {bin + "/tether-base", "--world", world_name, "--tracker", tracker,
                          "--lcm-url", url});
    start("tether-explorer", {bin + "/tether-explorer", "--world", world_name, "--spacing",
                              std::to_string(spacing), "--headings", std::to_string(headings),
                              "--out", out_dir, "--lcm-url", url});
    if (view) {
      start("tether-view", {bin + "/tether-view", "--world", world_name, "--lcm-url", url,
                            "--record", (fs::path(out_dir) / "session.mp4").string()});
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 1;
  }

  {
    // Which processes belong to this session, for a person (or a test) checking after it.
    std::ofstream pids(fs::path(out_dir) / "logs" / "children.txt");
    for (const auto& c : children) pids << c->name() << " " << c->pid() << "\n";
  }
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  while (true) {
    node.handle(100);
    if (tether::common::shutdownRequested()) {
      stop_reason = "interrupted";
      rc = 130;
      break;
    }
    if (prog.finished) {
      stop_reason = "plan done";
      break;
    }
    if (max_sim_s > 0 && prog.first_sim_utime > 0 &&
        (prog.sim_utime - prog.first_sim_utime) * 1e-6 >= max_sim_s) {
      stop_reason = "simulation time limit";
      break;
    }
    bool died = false;
    for (auto& c : children) {
      if (auto how = c->poll()) {
        std::cerr << "\ntether-session: " << c->name() << " ended unexpectedly (" << *how
                  << "); last lines of " << c->logPath() << ":\n" << c->logTail();
        died = true;
      }
    }
    if (died) {
      stop_reason = "a child process died";
      rc = 1;
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - prog.last_explorer_status).count() > stall_s) {
      std::cerr << "\ntether-session: no progress from the explorer for " << stall_s
                << " s (state " << prog.explorer_state << ", base " << prog.base_state
                << "); stopping\n";
      for (auto& c : children) std::cerr << "  " << c->name() << " log tail:\n" << c->logTail(5);
      stop_reason = "stalled";
      rc = 1;
      break;
    }
    if (now - last_print > std::chrono::seconds(1)) {
      last_print = now;
      const double wall = std::chrono::duration<double>(now - wall0).count();
      const double sim = (prog.sim_utime - prog.first_sim_utime) * 1e-6;
      const double eta = prog.done > 0 ? wall * (prog.total - prog.done) / prog.done : NAN;
      std::fprintf(stderr, "\r  waypoints %d/%d  captures %lld  sim %.1f s (x%.1f)  %s / base %s  ETA %s   ",
                   prog.done, prog.total, static_cast<long long>(prog.captures), sim,
                   wall > 0 ? sim / wall : 0.0, prog.explorer_state.c_str(), prog.base_state.c_str(),
                   formatDuration(eta).c_str());
      std::fflush(stderr);
    }
  }
  std::cerr << "\ntether-session: " << stop_reason << "; stopping processes\n";
  // The robots first, the simulator next, the logger last so that it records their final words.
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    if ((*it)->name() == "lcm-logger") continue;
    const std::string how = (*it)->stop(5.0);
    if (stop_reason == "plan done" && how != "exit 0")
      std::cerr << "  " << (*it)->name() << " ended with " << how << "\n";
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  children.front()->stop(5.0);
  children.clear();

  try {
    const std::string summary = tether::session::writeSessionReport(out_dir, world, stop_reason);
    std::cerr << "tether-session: report in " << out_dir << " (" << summary << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-session: could not write the report: " << e.what() << "\n";
    if (rc == 0) rc = 1;
  }
  return rc;
}
