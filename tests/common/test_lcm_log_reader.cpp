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

// A log of `n` odometry events, pose.x = first, first + 1, ..., first + n - 1.
std::string writeLog(const std::string& name, int n, int first = 0) {
  const std::string path = (fs::temp_directory_path() / name).string();
  lcm::LogFile out(path, "w");
  REQUIRE(out.good());
  for (int i = first; i < first + n; ++i) {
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

TEST_CASE("a session log recorded in parts reads as one log, from its first part", "[lcm_log]") {
  using tether::common::logParts;
  using tether::common::nextLogPart;
  CHECK(nextLogPart("runs/a/session.lcmlog") == "runs/a/session.1.lcmlog");
  CHECK(nextLogPart("runs/a/session.9.lcmlog") == "runs/a/session.10.lcmlog");
  CHECK(nextLogPart("capture") == "capture.1");
  CHECK(nextLogPart("capture.1") == "capture.2");

  const std::string first = writeLog("tether_log_reader_parts.lcmlog", 3);
  fs::remove(nextLogPart(nextLogPart(first)));  // no third part from an earlier run
  const std::string second = writeLog("tether_log_reader_parts.1.lcmlog", 2, 3);
  CHECK(logParts(first) == std::vector<std::string>{first, second});
  LcmLogReader all(first);
  CHECK(readX(all) == std::vector<double>{0, 1, 2, 3, 4});
  CHECK(all.position() == all.size());
  CHECK(all.size() == static_cast<long>(fs::file_size(first) + fs::file_size(second)));
  LcmLogReader later(second);  // a later part's own path: that part on
  CHECK(readX(later) == std::vector<double>{3, 4});
  fs::remove(second);
  LcmLogReader alone(first);
  CHECK(readX(alone) == std::vector<double>{0, 1, 2});
}
