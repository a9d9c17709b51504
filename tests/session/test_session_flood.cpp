// The flooder test: a tiny session with a hostile host on its bus (tether-session --flood,
// tether-flood publishing random bytes, other types' messages and absurd values on every
// channel) completes as a clean one does, and every process says what it rejected.
#include <catch2/catch.hpp>
#include <string>

#include "tests/session/session_runs.h"

using tether::testing::freshDir;
using tether::testing::readSummary;
using tether::testing::readText;
using tether::testing::runSessionProgram;

namespace {
int64_t sumOf(const nlohmann::json& by_reason) {
  int64_t n = 0;
  for (const auto& [reason, by_channel] : by_reason.items())
    for (const auto& [channel, count] : by_channel.items()) n += count.get<int64_t>();
  return n;
}
}  // namespace

TEST_CASE("a tiny session with a flooder at 500 Hz on its bus completes with no capture lost",
          "[session][faults][flood][multiprocess]") {
  const std::string out = freshDir("tether_session_flood");
  const int rc = runSessionProgram({"--world", "tiny", "--speed", "30", "--seed", "2", "--spacing",
                                    "0.5", "--flood", "500", "--out", out},
                                   out + ".launcher.log", 240.0);
  const std::string launcher_log = readText(out + ".launcher.log");
  INFO("launcher log: " << out << ".launcher.log\n" << launcher_log);
  REQUIRE(rc == 0);
  const auto s = readSummary(out);
  INFO(s.dump(2).substr(0, 20000));
  CHECK(s["stopped_because"] == "plan done");
  CHECK(s["captures"].get<int>() >= 6);
  CHECK(s["captures"] == s["captures_planned"]);
  CHECK(s["captures_duplicated"] == 0);
  CHECK(s["capture_events_duplicated_in_log"] == 0);
  CHECK(s["captures_in_log"] == s["captures"]);
  // The accuracy of a clean session (tests/session/test_session_faults.cpp's tolerance).
  CHECK(s["capture_error"]["fused_cm"]["rms"].get<double>() <= 2.0);
  CHECK(s["sim_s"].get<double>() < 3600.0);  // no forged time in the record

  // The flooder ran the whole session at its rate, with every kind.
  const auto& flood = s["flood"];
  REQUIRE(flood.is_object());
  CHECK(flood["rate_hz"] == 500.0);
  CHECK(flood["achieved_hz"].get<double>() > 400.0);
  CHECK(flood["sent"].get<int64_t>() > 1000);
  for (const char* kind : {"random", "foreign", "absurd"}) {
    INFO(kind);
    CHECK(flood["by_kind"].value(kind, 0) > 100);
  }

  // Every robot process counted what it refused, by reason and channel; nothing forged came
  // into the summary's processes.
  const auto& by = s["rejected"]["by_process"];
  for (const char* process : {"base", "explorer", "sim"}) {
    INFO(process);
    REQUIRE(by.contains(process));
    CHECK(sumOf(by[process]) > 0);
    CHECK(by[process].contains("undecodable"));
    CHECK(by[process].contains("invalid"));
  }
  CHECK(by["base"]["invalid"].value("BASE_LASER", 0) > 0);
  CHECK(by["explorer"]["undecodable"].value("TRACKER", 0) > 0);
  CHECK(by["launcher"]["invalid"].value("STATUS", 0) > 0);
  CHECK(by["session_log"]["invalid"].value("TRUTH", 0) > 0);
  CHECK(s["rejected"]["total"].get<int64_t>() >= sumOf(by["base"]) + sumOf(by["explorer"]));
  for (const auto& [name, p] : s["processes"].items()) {
    INFO(name);
    CHECK((name == "sim" || name == "base" || name == "explorer"));
  }
  // The launcher's last line says it.
  CHECK(launcher_log.find("bad messages rejected") != std::string::npos);
}
