// Sessions over a lossy radio link: tether-session --faults puts the simulator on a bus of its
// own with tether-relay between it and the robots.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <set>

#include "explorer_robot/capture_store.h"
#include "session/capture_log_repair.h"
#include "tests/session/session_runs.h"
#include "tether/capture_t.hpp"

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
// Rewrites the log without the CAPTURE events of `ids` (what a logger dropping them leaves).
void dropCaptureEvents(const std::string& log_path, const std::set<int64_t>& ids) {
  const std::string tmp = log_path + ".tmp";
  {
    lcm::LogFile in(log_path, "r"), out(tmp, "w");
    REQUIRE(in.good());
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel == "CAPTURE") {
        tether::capture_t c;
        REQUIRE(c.decode(ev->data, 0, ev->datalen) == ev->datalen);
        if (ids.count(c.capture_id)) continue;
      }
      lcm::LogEvent copy = *ev;
      REQUIRE(out.writeEvent(&copy) == 0);
    }
  }
  fs::rename(tmp, log_path);
}

// tether-learn's report of INPUT (what it read, by heading).
nlohmann::json learnReport(const std::string& input, const std::string& map) {
  const std::string cmd = tether::testing::binDir() + "/tether-learn " + input + " --out " + map +
                          " --quiet > " + map + ".log 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  std::ifstream in(fs::path(map).replace_extension(".report") / "report.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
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
    REQUIRE(faulty > 500);
    const double share = c["lost"].get<double>() / faulty;
    INFO(dir);
    CHECK(std::abs(share - 0.1) < 4 * std::sqrt(0.09 / faulty) + 0.002);
  }
  // The radio carries what the robots say to each other; the explorer's drivers are wired to it.
  const auto& from_explorer = s["radio_link"]["b_to_a"]["offered_by_channel"];
  CHECK(from_explorer.contains("EXPLORER_POSE"));
  CHECK(s["radio_link"]["a_to_b"]["offered_by_channel"].contains("TRACKER"));
  for (const char* wired : {"EXPLORER_ODOM", "EXPLORER_CAMERA", "TRUTH", "BASE_LASER"}) {
    INFO(wired);
    CHECK_FALSE(from_explorer.contains(wired));
    CHECK_FALSE(s["radio_link"]["a_to_b"]["offered_by_channel"].contains(wired));
  }
  // The tracker still corrects the explorer.
  CHECK(s["capture_error"]["fused_cm"]["rms"].get<double>() <= 2.0);
  // Written again from the log, the report keeps what only the launcher knew.
  REQUIRE(runSessionProgram({"--world", "tiny", "--report-only", "--out", out}, out + ".report.log",
                            60.0) == 0);
  const auto again = readSummary(out);
  CHECK(again["radio_link"] == s["radio_link"]);
  CHECK(again["faults"] == s["faults"]);
  CHECK(again["captures_in_log"] == s["captures"]);

  // The logger drops three captures; the repair puts them back, and tether-learn reads the same
  // images from the log as from the directory.
  const std::string log = (fs::path(out) / "session.lcmlog").string();
  const int n = s["captures"];
  dropCaptureEvents(log, {0, 3, n - 1});
  CHECK(tether::session::checkCaptureLog(log, out).missing == 3);
  CHECK(tether::session::completeCaptureLog(log, out).missing_ids ==
        std::vector<int64_t>{0, 3, n - 1});
  CHECK(tether::session::checkCaptureLog(log, out).missing == 0);
  const auto from_dir = learnReport(out, out + "/from_dir.tlm");
  const auto from_log = learnReport(log, out + "/from_log.tlm");
  REQUIRE(from_dir["headings"].size() == from_log["headings"].size());
  int images = 0;
  for (std::size_t h = 0; h < from_dir["headings"].size(); ++h) {
    const auto& d = from_dir["headings"][h];
    const auto& l = from_log["headings"][h];
    INFO("heading " << d["heading_id"]);
    CHECK(d["images"] == l["images"]);
    // The same images; which of two equally placed ones bootstraps may differ, as the index
    // keeps poses to 10 digits and the log to full precision.
    auto sorted = [](const nlohmann::json& a) {
      auto v = a.get<std::vector<int>>();
      std::sort(v.begin(), v.end());
      return v;
    };
    CHECK(sorted(d["bootstrap_images"]) == sorted(l["bootstrap_images"]));
    CHECK(d["candidates_bootstrap"] == l["candidates_bootstrap"]);
    images += d["images"].get<int>();
  }
  CHECK(images == n);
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
  // Nothing crossed for 5 s of the robots' time, either way (how much that is depends on what
  // the robots were doing: the explorer says little while it stands and waits).
  int in_outage = 0;
  for (const char* dir : {"a_to_b", "b_to_a"}) {
    INFO(dir);
    CHECK(s["radio_link"][dir]["lost_in_outage"].get<int>() > 0);
    CHECK(s["radio_link"][dir]["lost"] == 0);
    in_outage += s["radio_link"][dir]["lost_in_outage"].get<int>();
  }
  CHECK(in_outage > 10);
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
