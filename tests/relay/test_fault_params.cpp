#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/param_reader.h"
#include "relay/fault_params.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
std::string writeYaml(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST_CASE("burst outages are S@T", "[relay]") {
  const auto o = tether::relay::parseBurstOutage("5@30.5");
  CHECK(o.duration_s == 5.0);
  CHECK(o.start_s == 30.5);
  CHECK(o.covers(30.5));
  CHECK_FALSE(o.covers(35.5));
  CHECK(tether::relay::formatBurstOutage(o) == "5@30.5");
  for (const char* bad : {"5", "5@", "@3", "x@3", "-1@3", "5@3s"})
    CHECK_THROWS_WITH(tether::relay::parseBurstOutage(bad), Contains(bad));
}

TEST_CASE("faults in simulated time are scaled to the wall clock", "[relay]") {
  tether::relay::FaultParams p;
  p.loss = 0.1;
  p.outage = tether::relay::parseBurstOutage("5@30");
  p.delay_ms = 60;
  p.jitter_ms = 30;
  const auto w = tether::relay::onWallClock(p, 30.0);
  CHECK(w.outage.duration_s == Approx(5.0 / 30));
  CHECK(w.outage.start_s == Approx(1.0));
  CHECK(w.delay_ms == Approx(2.0));
  CHECK(w.jitter_ms == Approx(1.0));
  CHECK(w.loss == 0.1);
  CHECK_THROWS_WITH(tether::relay::onWallClock(p, 0.0), Contains("time scale"));
}

TEST_CASE("a faults file is read, and a bad one names file, key and value", "[relay]") {
  const std::string good = writeYaml("tether_faults_good.yaml",
                                     "loss: 0.1\nburst_outage: 5@20\ndelay_ms: 30\n"
                                     "jitter_ms: 5\nduplicate: 0.01\nreorder: 0.02\nseed: 4\n"
                                     "channels: EXPLORER_.*\n");
  const auto p = tether::relay::readFaultsFile(good);
  CHECK(p.loss == 0.1);
  CHECK(p.outage.duration_s == 5.0);
  CHECK(p.outage.start_s == 20.0);
  CHECK(p.delay_ms == 30.0);
  CHECK(p.jitter_ms == 5.0);
  CHECK(p.duplicate == 0.01);
  CHECK(p.reorder == 0.02);
  CHECK(p.seed == 4);
  CHECK(p.channels == "EXPLORER_.*");

  struct Bad {
    std::string yaml, key, value;
  };
  for (const Bad& b : {Bad{"loss: 1.5\n", "loss", "1.5"}, Bad{"loss: lots\n", "loss", "lots"},
                       Bad{"burst_outage: 5\n", "burst_outage", "5"},
                       Bad{"channels: '(['\n", "channels", "(["}, Bad{"los: 0.1\n", "los", ""}}) {
    const std::string f = writeYaml("tether_faults_bad.yaml", b.yaml);
    INFO(b.yaml);
    try {
      tether::relay::readFaultsFile(f);
      FAIL("accepted");
    } catch (const tether::common::ParamError& e) {
      CHECK_THAT(e.what(), Contains(f) && Contains(b.key) && Contains(b.value));
    }
  }
}
