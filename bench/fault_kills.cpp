#include "bench/fault_kills.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <thread>

#include "bench/sibling_programs.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kWorld = "tiny";
const std::vector<std::string> kTargets{"tether-sim", "tether-base", "tether-explorer",
                                        "lcm-logger", "launcher"};

// The file's JSON object; an empty object when it is missing or no object (a run that failed).
nlohmann::json readJson(const fs::path& p) {
  try {
    nlohmann::json j = readProgramJson(p.string());
    return j.is_object() ? j : nlohmann::json::object();
  } catch (const std::exception&) {
    return nlohmann::json::object();
  }
}

std::string sessionCommand(const BenchOptions& opt, const fs::path& out) {
  return programDir() + "/tether-session --world " + kWorld + " --spacing 0.2 --headings 4" +
         " --speed 30 --seed " + std::to_string(opt.seed) + " --profile " + profileName(opt) +
         " --out '" + out.string() + "'";
}

// Starts `command` (through the shell, which execs it: the pid is the program's), its output
// appended to `log`.
pid_t startProgram(const std::string& command, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string line = "exec " + command + " >> '" + log.string() + "' 2>&1";
    ::execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The pid of the session's process `name` (OUT/logs/children.txt); -1 when not (yet) there.
pid_t childNamed(const fs::path& out, const std::string& name) {
  std::ifstream in(out / "logs" / "children.txt");
  std::string n;
  pid_t pid = -1;
  while (in >> n >> pid)
    if (n == name) return pid;
  return -1;
}

// One session killed: `target` after `at_s` wall seconds. Whether the kill landed (the session
// was still running), and the captures stored then.
nlohmann::json killSession(const BenchOptions& opt, const fs::path& out, const std::string& target,
                           double at_s) {
  fs::remove_all(out);
  const pid_t launcher = startProgram(sessionCommand(opt, out), out.string() + ".log");
  std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
  const pid_t victim = target == "launcher" ? launcher : childNamed(out, target);
  const bool landed = victim > 0 && ::kill(victim, SIGKILL) == 0;
  waitFor(launcher);
  std::ifstream index(out / "captures" / "index.csv");
  int lines = 0;
  for (std::string l; std::getline(index, l);) ++lines;
  return {{"process", target},
          {"at_wall_s", at_s},
          {"landed", landed},
          {"captures_at_kill", std::max(0, lines - 1)}};
}

// The session's map learned and scored: landmarks kept, the demo experiment's error.
nlohmann::json scoreSession(const BenchOptions& opt, const fs::path& out,
                            const std::string& calibration) {
  const std::string bin = programDir();
  const fs::path map = out / "map.tlm";
  nlohmann::json r;
  try {  // a map that cannot be scored is a figure (null), not the end of the campaign
    runProgram(bin + "/tether-learn '" + out.string() + "' --out '" + map.string() + "'" +
                   calibration + " --quiet",
               "tether-learn");
    runProgram(bin + "/tether-experiment demo --quick --no-peer --seed " +
                   std::to_string(opt.seed) + " --profile " + profileName(opt) + " --session '" +
                   out.string() + "' --map '" + map.string() + "' --out '" +
                   (out / "loc").string() + "'",
               "tether-experiment demo");
  } catch (const std::exception& e) {
    r["score_error"] = e.what();
  }
  const nlohmann::json s = readJson(out / "summary.json");
  nlohmann::json m = readJson(out / "loc" / "results.json").value("metrics", nlohmann::json());
  if (!m.is_object()) m = nlohmann::json::object();
  r["completed"] = s.value("stopped_because", "") == "plan done";
  const int captures = s.value("captures", 0), planned = s.value("captures_planned", 0);
  r["captures"] = captures;
  r["captures_lost"] = std::max(0, planned - captures) + (captures - s.value("captures_in_log", 0));
  r["captures_duplicated"] =
      s.value("captures_duplicated", 0) + s.value("capture_events_duplicated_in_log", 0);
  r["log_parts"] = s.value("log_parts", 1);
  r["fused_rms_cm"] = s.value("/capture_error/fused_cm/rms"_json_pointer, -1.0);
  r["map_landmarks"] = readJson(out / "map.report" / "report.json").value("kept", 0);
  if (m.contains("/truth/mean_cm"_json_pointer)) {
    r["exp_mean_cm"] = m["/truth/mean_cm"_json_pointer];
    r["exp_rejected"] = m.value("rejected", -1);
  }
  return r;
}

// Mean, min and max of runs[i][key] / reference[key].
nlohmann::json ratio(const nlohmann::json& runs, const nlohmann::json& reference, const char* key) {
  const double ref = reference.value(key, 0.0);
  double sum = 0, lo = 1e300, hi = -1e300;
  int n = 0;
  for (const auto& r : runs) {
    if (!r.contains(key) || ref <= 0) continue;
    const double q = r[key].get<double>() / ref;
    sum += q;
    lo = std::min(lo, q);
    hi = std::max(hi, q);
    ++n;
  }
  if (n == 0) return nullptr;
  return {{"mean", sum / n}, {"min", lo}, {"max", hi}};
}

}  // namespace

nlohmann::json runKillCampaign(const BenchOptions& opt, int runs) {
  if (runs <= 0) runs = opt.quick ? 5 : 20;
  const fs::path root =
      fs::temp_directory_path() / ("tether_bench_kills_" + std::to_string(::getpid()));
  fs::create_directories(root);
  const std::string calibration =
      opt.profile == sim::SensorProfile::kRealistic
          ? calibrateExplorerCamera((root / "calibration").string(), kWorld, opt.seed)
          : "";
  // Two unbroken sessions: the reference, and how much a second one differs from it.
  nlohmann::json reference, repeat;
  double reference_wall_s = 0;
  for (nlohmann::json* ref : {&reference, &repeat}) {
    const fs::path out = root / (ref == &reference ? "reference" : "repeat");
    const double wall = runProgram(sessionCommand(opt, out), "tether-session");
    if (ref == &reference) reference_wall_s = wall;
    *ref = scoreSession(opt, out, calibration);
    (*ref)["wall_s"] = wall;
  }
  std::mt19937 rng(opt.seed);
  std::uniform_real_distribution<double> when(0.1, 0.9);
  nlohmann::json all = nlohmann::json::array();
  for (int i = 0; i < runs; ++i) {
    const std::string target = kTargets[rng() % kTargets.size()];
    const double at = when(rng) * reference_wall_s;
    const fs::path out = root / ("kill" + std::to_string(i));
    std::cerr << "bench: faults: kill " << i + 1 << "/" << runs << ": " << target << " after " << at
              << " s\n";
    nlohmann::json r = killSession(opt, out, target, at);
    try {
      runProgram(programDir() + "/tether-session --resume '" + out.string() + "'",
                 "tether-session --resume");
      r.update(scoreSession(opt, out, calibration));
    } catch (const std::exception& e) {
      r["completed"] = false;
      r["error"] = e.what();
    }
    all.push_back(r);
  }
  nlohmann::json out;
  out["world"] = kWorld;
  out["session"] = "the demo's: spacing 0.2 m, 4 headings, speed 30";
  out["runs"] = runs;
  int completed = 0, landed = 0, lost = 0, duplicated = 0;
  nlohmann::json by = nlohmann::json::object();
  for (const auto& r : all) {
    const bool ok = r.value("completed", false);
    completed += ok;
    landed += r.value("landed", false);
    lost += r.value("captures_lost", 0);
    duplicated += r.value("captures_duplicated", 0);
    auto& b = by[r["process"].get<std::string>()];
    if (!b.is_object()) b = {{"runs", 0}, {"completed", 0}};
    b["runs"] = b.value("runs", 0) + 1;
    b["completed"] = b.value("completed", 0) + (ok ? 1 : 0);
  }
  out["completed"] = completed;
  out["kills_landed"] = landed;
  out["captures_lost"] = lost;
  out["captures_duplicated"] = duplicated;
  out["map_landmarks_ratio"] = ratio(all, reference, "map_landmarks");
  out["exp_error_ratio"] = ratio(all, reference, "exp_mean_cm");
  // How much a second unbroken session differs from the reference: the scale of the ratios.
  const nlohmann::json again = nlohmann::json::array({repeat});
  out["repeat_landmarks_ratio"] = ratio(again, reference, "map_landmarks");
  out["repeat_error_ratio"] = ratio(again, reference, "exp_mean_cm");
  out["by_process"] = by;
  out["reference"] = reference;
  out["repeat"] = repeat;
  out["kills"] = all;
  if (completed == runs) fs::remove_all(root);
  return out;
}

}  // namespace tether::bench
