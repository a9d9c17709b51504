// Sessions over a lossy radio link: tether-session --faults puts the simulator on a bus of its
// own with tether-relay between it and the robots.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "explorer_robot/capture_store.h"
#include "session/capture_log_repair.h"
#include "tests/session/session_runs.h"

namespace fs = std::filesystem;
using tether::testing::freshDir;
using tether::testing::readSummary;
using tether::testing::readText;
using tether::testing::runSessionProgram;

namespace {
std::string writeFaults(const std::string& name, const std::string& yaml) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << yaml;
  return p.string();
}
}  // namespace

TEST_CASE("a tiny session over a 10 % lossy radio link completes with no capture lost",
          "[session][faults][multiprocess]") {
  const std::string out = freshDir("tether_session_loss10");
  const std::string faults = writeFaults("tether_loss10.yaml", "loss: 0.1\nseed: 3\n");
  const int rc = runSessionProgram({"--world", "tiny", "--speed", "30", "--seed", "3", "--spacing",
                                    "0.5", "--faults", faults, "--out", out},
                                   out + ".launcher.log", 240.0);
  INFO("launcher log: " << out << ".launcher.log\n" << readText(out + ".launcher.log"));
  REQUIRE(rc == 0);
  const auto s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["stopped_because"] == "plan done");
  // Every capture planned was taken once, and the log holds every one.
  CHECK(s["captures"].get<int>() >= 6);
  CHECK(s["captures"] == s["captures_planned"]);
  CHECK(s["captures_duplicated"] == 0);
  CHECK(s["captures_in_log"] == s["captures"]);
  CHECK(s["captures_missing_from_log_before_repair"].get<int>() >= 0);
  const auto check =
      tether::session::checkCaptureLog((fs::path(out) / "session.lcmlog").string(), out);
  CHECK(check.missing == 0);
  // The link lost about a tenth of what crossed, both ways.
  CHECK(s["faults"]["loss"] == 0.1);
  CHECK(s["faults"]["file"] == faults);
  for (const char* dir : {"a_to_b", "b_to_a"}) {
    const auto& c = s["radio_link"][dir];
    const double faulty = c["offered"].get<double>() - c["passed"].get<double>();
    REQUIRE(faulty > 1000);
    const double share = c["lost"].get<double>() / faulty;
    INFO(dir);
    CHECK(std::abs(share - 0.1) < 4 * std::sqrt(0.09 / faulty) + 0.002);
  }
  CHECK(s["radio_link"]["b_to_a"]["passed"].get<int>() > 0);  // TRUTH crossed unharmed
  // The tracker still corrects the explorer.
  CHECK(s["capture_error"]["fused_cm"]["rms"].get<double>() <= 2.0);
  // Written again from the log, the report keeps what only the launcher knew.
  REQUIRE(runSessionProgram({"--world", "tiny", "--report-only", "--out", out}, out + ".report.log",
                            60.0) == 0);
  const auto again = readSummary(out);
  CHECK(again["radio_link"] == s["radio_link"]);
  CHECK(again["faults"] == s["faults"]);
  CHECK(again["captures_in_log"] == s["captures"]);
}

TEST_CASE("a tiny session through a 5 s outage of every channel completes with no capture lost",
          "[session][faults][multiprocess]") {
  const std::string out = freshDir("tether_session_outage");
  // 5 s of the robots' time (the relay runs at the session's speed), 40 s in: on the first leg.
  const std::string faults =
      writeFaults("tether_outage.yaml", "burst_outage: \"5@40\"\nchannels: \".*\"\n");
  const int rc = runSessionProgram({"--world", "tiny", "--speed", "30", "--seed", "1", "--spacing",
                                    "0.5", "--faults", faults, "--out", out},
                                   out + ".launcher.log", 240.0);
  INFO("launcher log: " << out << ".launcher.log\n" << readText(out + ".launcher.log"));
  REQUIRE(rc == 0);
  const auto s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["stopped_because"] == "plan done");
  CHECK(s["faults"]["burst_outage"] == "5@40");
  // Nothing crossed from the simulator for 5 s: at 30x, about 5 / 30 s of its messages.
  const auto& from_sim = s["radio_link"]["b_to_a"];
  CHECK(from_sim["lost_in_outage"].get<int>() > 100);
  CHECK(from_sim["lost"] == 0);
  CHECK(s["captures"].get<int>() >= 6);
  CHECK(s["captures"] == s["captures_planned"]);
  CHECK(s["captures_duplicated"] == 0);
  CHECK(s["captures_in_log"] == s["captures"]);
  CHECK(s["capture_error"]["fused_cm"]["rms"].get<double>() <= 2.0);
}

TEST_CASE("a bad faults file stops the session before anything starts, naming file, key, value",
          "[session][faults]") {
  const std::string out = freshDir("tether_session_bad_faults");
  const std::string faults = writeFaults("tether_bad_faults.yaml", "loss: 0.1\nreorder: 2\n");
  const int rc =
      runSessionProgram({"--world", "tiny", "--faults", faults, "--out", out}, out + ".log", 30.0);
  CHECK(rc == 2);
  const std::string log = readText(out + ".log");
  CHECK(log.find(faults) != std::string::npos);
  CHECK(log.find("reorder") != std::string::npos);
  CHECK(log.find("'2'") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}
