#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/lcm_log_reader.h"
#include "tether/odometry_t.hpp"

namespace fs = std::filesystem;
using tether::common::LcmLogReader;

namespace {

// A log of `n` odometry events, pose.x = 0, 1, ..., n-1.
std::string writeLog(const std::string& name, int n) {
  const std::string path = (fs::temp_directory_path() / name).string();
  lcm::LogFile out(path, "w");
  REQUIRE(out.good());
  for (int i = 0; i < n; ++i) {
    tether::odometry_t m{};
    m.utime = 1000 * i;
    m.pose.x = i;
    std::vector<uint8_t> buf(m.getEncodedSize());
    m.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent ev;
    ev.eventnum = i;
    ev.timestamp = m.utime;
    ev.channel = "ODOM";
    ev.datalen = static_cast<int32_t>(buf.size());
    ev.data = buf.data();
    REQUIRE(out.writeEvent(&ev) == 0);
  }
  return path;
}

std::vector<double> readX(LcmLogReader& in) {
  std::vector<double> xs;
  while (const lcm::LogEvent* ev = in.next()) {
    tether::odometry_t m;
    if (tether::common::decodeEvent(*ev, m)) xs.push_back(m.pose.x);
  }
  return xs;
}

}  // namespace

TEST_CASE("the log reader reads every event of an intact log", "[lcm_log]") {
  const std::string path = writeLog("tether_log_reader_intact.lcmlog", 5);
  LcmLogReader in(path);
  CHECK(readX(in) == std::vector<double>{0, 1, 2, 3, 4});
  CHECK(in.damagedRegions() == 0);
  CHECK(in.position() == in.size());
}

TEST_CASE("the log reader steps over damaged bytes and reads the events after them", "[lcm_log]") {
  const std::string path = writeLog("tether_log_reader_damaged.lcmlog", 6);
  const auto size = fs::file_size(path);
  {
    // A torn third event: its channel length (header bytes 20-23) is absurd, and LogFile alone
    // stops there for good.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const auto event = size / 6;  // the events are of one size
    f.seekp(static_cast<std::streamoff>(2 * event + 20));
    const char junk[4] = {'\x7f', '\x7f', '\x7f', '\x7f'};
    f.write(junk, sizeof junk);
  }
  LcmLogReader in(path);
  const std::vector<double> xs = readX(in);
  CHECK(xs == std::vector<double>{0, 1, 3, 4, 5});
  CHECK(in.damagedRegions() == 1);
  CHECK(in.lastDamage().find("resumed at byte") != std::string::npos);
}

TEST_CASE("a payload that does not decode is reported, not thrown", "[lcm_log]") {
  lcm::LogEvent ev;
  std::vector<uint8_t> junk(40, 0xff);
  ev.data = junk.data();
  ev.datalen = static_cast<int32_t>(junk.size());
  tether::odometry_t m;
  CHECK_FALSE(tether::common::decodeEvent(ev, m));
  CHECK_THROWS_WITH(LcmLogReader("/nonexistent/tether.lcmlog"),
                    Catch::Contains("/nonexistent/tether.lcmlog"));
}
