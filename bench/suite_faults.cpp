// Suite `faults`: tiny mapping sessions over a lossy radio link (tether-session --faults: the
// explorer on a bus of its own, tether-relay carrying what the robots say to each other) at
// several loss rates,
// and one with a 5 s outage (simulated time) of every channel in the middle of the session. Per
// run: whether it completed, captures lost (planned but not taken, or not in the log) or
// duplicated, the fused capture error, the explorer's recovery events, wall time. And one with
// a hostile host on the bus (tether-session --flood): what every process rejected. And the kill
// campaign (bench/fault_kills.h): processes killed outright, sessions resumed.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/fault_kills.h"
#include "bench/sibling_programs.h"
#include "bench/suite_registry.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

constexpr double kSpeed = 30.0;

// Where this bench's sessions and faults files go.
fs::path runsDir() {
  return fs::temp_directory_path() / ("tether_bench_faults_" + std::to_string(::getpid()));
}

// Explorer counter `name` of a summary (-1 when it has none).
int64_t explorerCounter(const nlohmann::json& s, const std::string& name) {
  const auto& p = s.value("processes", nlohmann::json::object());
  if (!p.contains("explorer")) return -1;
  return p["explorer"]["counters"].value(name, int64_t{-1});
}

// One session with these fault options (--faults FILE, --flood RATE); its figures. The
// faults file, if any, is removed with the session when it completed.
nlohmann::json runFaultySession(const BenchOptions& opt, const std::string& fault_args,
                                const std::string& tag, const fs::path& faults = {}) {
  const std::string world = opt.world.empty() ? "tiny" : opt.world;
  const fs::path out = runsDir() / tag;
  fs::create_directories(runsDir());
  fs::remove_all(out);
  std::ostringstream cmd;
  cmd << programDir() << "/tether-session --world " << world << " --speed " << kSpeed << " --seed "
      << opt.seed << " --profile " << profileName(opt) << " --spacing 0.5"
      << " --stall-timeout 60 " << fault_args << " --out " << out.string();
  nlohmann::json r;
  const auto t0 = std::chrono::steady_clock::now();
  bool exited_ok = true;
  try {
    runProgram(cmd.str(), "tether-session");
  } catch (const std::exception& e) {
    std::cerr << "bench: " << e.what() << "\n";
    exited_ok = false;
  }
  r["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream in(out / "summary.json");
  if (!in) {
    r["completed"] = false;
    r["error"] = "no summary.json (see " + out.string() + ")";
    return r;
  }
  const nlohmann::json s = nlohmann::json::parse(in);
  const int captures = s["captures"], planned = s.value("captures_planned", 0);
  const int in_log = s["captures_in_log"];
  r["completed"] = exited_ok && s["stopped_because"] == "plan done";
  r["captures"] = captures;
  r["captures_planned"] = planned;
  r["captures_lost"] = std::max(0, planned - captures) + (captures - in_log);
  r["captures_duplicated"] =
      s.value("captures_duplicated", 0) + s.value("capture_events_duplicated_in_log", 0);
  r["captures_missing_from_log_before_repair"] =
      s.value("captures_missing_from_log_before_repair", 0);
  r["fused_rms_cm"] = s["capture_error"]["fused_cm"]["rms"];
  r["fused_max_cm"] = s["capture_error"]["fused_cm"]["max"];
  r["recovery"] = {
      {"capture_retries", explorerCounter(s, "capture_retries")},
      {"lost_events", explorerCounter(s, "lost_events")},
      {"captures_without_fresh_fix", explorerCounter(s, "captures_without_fresh_fix")}};
  if (s.contains("radio_link")) r["radio_link"] = s["radio_link"];
  r["sim_s"] = s["sim_s"];
  r["summary"] = s;              // for the parts' own figures; dropped by them
  if (r["completed"] == true) {  // a failed run is kept for a look
    fs::remove_all(out);
    if (!faults.empty()) fs::remove(faults);
  }
  return r;
}

// One session over a link with the faults of `yaml`.
nlohmann::json runOverLink(const BenchOptions& opt, const std::string& yaml,
                           const std::string& tag) {
  const fs::path faults = runsDir() / (tag + ".yaml");
  fs::create_directories(runsDir());
  std::ofstream(faults) << yaml;
  nlohmann::json r = runFaultySession(opt, "--faults " + faults.string(), tag, faults);
  r.erase("summary");
  return r;
}

// A hostile host on the session's bus at the flooder's highest rate: what each process
// rejected (all reasons and channels summed), and whether the session noticed.
nlohmann::json runHostile(const BenchOptions& opt) {
  constexpr double kRate = 2000.0;
  std::cerr << "bench: faults: hostile bus, tether-flood at " << kRate << " Hz\n";
  nlohmann::json r = runFaultySession(opt, "--flood " + std::to_string(kRate), "hostile");
  r["flood_hz"] = kRate;
  if (r.contains("summary")) {
    const nlohmann::json& s = r["summary"];
    const nlohmann::json rej = s.value("rejected", nlohmann::json::object());
    const nlohmann::json by_process = rej.value("by_process", nlohmann::json::object());
    nlohmann::json by = nlohmann::json::object();
    for (const auto& [process, reasons] : by_process.items()) {
      int64_t n = 0;
      for (const auto& [reason, channels] : reasons.items())
        for (const auto& [channel, count] : channels.items()) n += count.get<int64_t>();
      by[process] = n;
    }
    r["rejected"] = {{"total", rej.value("total", int64_t{0})}, {"by_process", by}};
    const nlohmann::json flood = s.value("flood", nlohmann::json::object());
    r["flood_sent"] = flood.value("sent", int64_t{0});
    r["flood_achieved_hz"] = flood.value("achieved_hz", 0.0);
    r["flood_by_kind"] = flood.value("by_kind", nlohmann::json::object());
    r["flood_10mb_strings"] =
        flood.value("by_what", nlohmann::json::object()).value("string_10mb", int64_t{0});
    r.erase("summary");
  }
  return r;
}

std::string lossYaml(double loss, unsigned seed) {
  std::ostringstream y;
  y << "loss: " << loss << "\nseed: " << seed << "\n";
  return y.str();
}

nlohmann::json runFaultsSuite(const BenchOptions& opt) {
  // Parts, as `tether-bench faults hostile` (none: all of them).
  const std::set<std::string> parts(opt.args.begin(), opt.args.end());
  for (const auto& p : parts) {
    if (!std::set<std::string>{"loss", "outage", "delay", "hostile", "kills"}.count(p))
      throw std::invalid_argument("faults: unknown part '" + p +
                                  "' (loss, outage, delay, hostile, kills)");
  }
  auto wanted = [&](const char* part) { return parts.empty() || parts.count(part) > 0; };
  nlohmann::json out;
  out["world"] = opt.world.empty() ? "tiny" : opt.world;
  out["speed"] = kSpeed;
  if (wanted("hostile")) out["hostile"] = runHostile(opt);
  if (wanted("kills")) out["kills"] = runKillCampaign(opt);
  const std::vector<double> rates =
      opt.quick ? std::vector<double>{0.0, 0.1} : std::vector<double>{0.0, 0.01, 0.05, 0.1, 0.2};
  double clean_sim_s = 0.0;
  for (double loss : wanted("loss") ? rates : std::vector<double>{}) {
    std::cerr << "bench: faults: loss " << loss << "\n";
    nlohmann::json r = runOverLink(opt, lossYaml(loss, opt.seed), "loss" + std::to_string(loss));
    r["loss"] = loss;
    if (loss == 0.0 && r.contains("sim_s")) clean_sim_s = r["sim_s"];
    out["loss"].push_back(r);
  }
  if (wanted("outage")) {
    // Half way through the clean run's simulated time, when the explorer is on its legs; the
    // session gives the relay its speed, so the outage lasts 5 s of the robots' time.
    const int at = static_cast<int>(std::max(10.0, 0.5 * clean_sim_s));
    std::ostringstream y;
    y << "burst_outage: \"5@" << at << "\"\nchannels: \".*\"\nseed: " << opt.seed << "\n";
    std::cerr << "bench: faults: outage 5 s at " << at << " s\n";
    nlohmann::json o = runOverLink(opt, y.str(), "outage");
    o["loss"] = 0.0;
    o["burst_outage"] = "5@" + std::to_string(at);
    out["outage"] = o;
  }
  if (!opt.quick && wanted("delay")) {
    // Beyond loss: latency (simulated ms each way, jitter a third of it), where the robots'
    // control loops meet it.
    for (int delay : {50, 150, 300, 600}) {
      std::cerr << "bench: faults: delay " << delay << " ms\n";
      std::ostringstream d;
      d << "delay_ms: " << delay << "\njitter_ms: " << delay / 3 << "\nseed: " << opt.seed << "\n";
      nlohmann::json r = runOverLink(opt, d.str(), "delay" + std::to_string(delay));
      r["delay_ms"] = delay;
      r["jitter_ms"] = delay / 3;
      out["delay"].push_back(r);
    }
  }
  const fs::path dir = runsDir();
  std::error_code ec;
  fs::remove(dir, ec);  // only when every run completed and left nothing
  return out;
}

const bool registered = registerSuite(
    "faults",
    "tiny sessions over a lossy radio link (tether-relay): 0-20 % loss and a 5 s outage; "
    "and with a hostile host on the bus (tether-flood at 2 kHz): completed, captures lost / "
    "duplicated, fused error, messages rejected, wall time; and 20 seeded kill -9s of a session's "
    "processes, each session resumed and its map scored [args: loss outage delay hostile kills]",
    runFaultsSuite);

}  // namespace
}  // namespace tether::bench
