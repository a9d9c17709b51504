// tether-log's verbs on the sample logs of logs/, and check on a session whose log lost a
// capture, through the library and through the program.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <set>
#include <sstream>

#include "common/image_codec.h"
#include "explorer_robot/capture_store.h"
#include "logtool/log_check.h"
#include "logtool/log_copy.h"
#include "logtool/log_summary.h"
#include "tether/capture_t.hpp"
#include "tether/odometry_t.hpp"

namespace fs = std::filesystem;
using namespace tether::logtool;

namespace {

const std::string kOldSample =
    std::string(TETHER_SOURCE_DIR) + "/logs/sample_tiny_laser_f32.lcmlog";
const std::string kSample = std::string(TETHER_SOURCE_DIR) + "/logs/sample_tiny.lcmlog";
const std::string kTool = std::string(TETHER_BINARY_DIR) + "/bin/tether-log";

struct Event {
  std::string channel;
  int64_t timestamp;
};

std::vector<Event> readAll(const std::string& path) {
  lcm::LogFile log(path, "r");
  REQUIRE(log.good());
  std::vector<Event> out;
  while (const lcm::LogEvent* ev = log.readNextEvent()) out.push_back({ev->channel, ev->timestamp});
  return out;
}

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("tether_log_" + name)).string();
}

template <typename Msg>
void writeEvent(lcm::LogFile& log, const std::string& channel, const Msg& m, int64_t t) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm::LogEvent ev{};
  ev.timestamp = t;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(buf.size());
  ev.data = buf.data();
  REQUIRE(log.writeEvent(&ev) == 0);
}

// A session of n captures in its store; the log has a CAPTURE event for each but `dropped`.
std::string makeSession(const std::string& name, int n, const std::set<int>& dropped) {
  const std::string dir = tempPath(name);
  fs::remove_all(dir);
  tether::explorer_robot::CaptureStore store(dir);
  lcm::LogFile log(dir + "/session.lcmlog", "w");
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(90));
  for (int i = 0; i < n; ++i) {
    const int64_t t = 1000000 * (i + 1);
    tether::explorer_robot::CaptureRecord r;
    r.utime = t;
    r.waypoint_id = i;
    r = store.append(r, img);
    tether::capture_t c{};
    c.utime = t;
    c.capture_id = r.capture_id;
    c.waypoint_id = i;
    c.image = tether::common::encodeImage(img, tether::image_t::PNG, t, {30, 30, 15.5, 11.5});
    tether::odometry_t o{};
    o.utime = t;
    writeEvent(log, "EXPLORER_ODOM", o, t);
    if (!dropped.count(i)) writeEvent(log, "CAPTURE", c, t + 5);
  }
  return dir;
}

int run(const std::string& args, std::string* out = nullptr) {
  const std::string file = tempPath("stdout.txt");
  const int status = std::system((kTool + " -q " + args + " > " + file).c_str());
  if (out) {
    std::ifstream f(file);
    std::stringstream s;
    s << f.rdbuf();
    *out = s.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("info accounts for every event and byte of the sample logs", "[logtool]") {
  for (const std::string& path : {kOldSample, kSample}) {
    INFO(path);
    const LogSummary s = summarizeLog(path);
    const std::vector<Event> events = readAll(path);
    CHECK(s.events == static_cast<int64_t>(events.size()));
    CHECK(s.damaged_regions == 0);
    int64_t bytes = 0, n = 0;
    std::map<std::string, int64_t> by_channel;
    for (const auto& e : events) ++by_channel[e.channel];
    for (const auto& c : s.channels) {
      bytes += c.bytes;
      n += c.events;
      CHECK(c.events == by_channel[c.name]);
      CHECK(c.types.size() == 1);  // one type a channel
    }
    CHECK(bytes == s.file_bytes);  // headers, channel names and messages: the whole file
    CHECK(n == s.events);
    CHECK(s.first_utime == events.front().timestamp);
    CHECK(s.durationS() > 1.0);
  }
  // The laser's type names the log's age.
  auto laserType = [](const LogSummary& s) {
    for (const auto& c : s.channels)
      if (c.name == "BASE_LASER") return c.types.begin()->first;
    return std::string("none");
  };
  CHECK(laserType(summarizeLog(kOldSample)) == "laser_scan_f32_t");
  CHECK(laserType(summarizeLog(kSample)) == "laser_scan_t");
  // Rates are events a second of the log's clock: the sample's simulator ran at 10 times real
  // time, and scans 10 Hz of simulated time.
  for (const auto& c : summarizeLog(kOldSample).channels) {
    if (c.name == "BASE_LASER") CHECK(c.rateHz() == Approx(100.0).epsilon(0.1));
  }
}

TEST_CASE("cut keeps the events of its window and filter those of its channels", "[logtool]") {
  const std::vector<Event> all = readAll(kOldSample);
  const int64_t t0 = all.front().timestamp;
  const std::string cut_path = tempPath("cut.lcmlog"), filter_path = tempPath("filter.lcmlog");
  const CopyResult c = cutLog(kOldSample, cut_path, 0.5, 1.5);
  int64_t expected = 0;
  for (const auto& e : all) expected += e.timestamp - t0 >= 500000 && e.timestamp - t0 < 1500000;
  REQUIRE(expected > 100);
  CHECK(c.read == static_cast<int64_t>(all.size()));
  CHECK(c.written == expected);
  const std::vector<Event> cut = readAll(cut_path);
  CHECK(static_cast<int64_t>(cut.size()) == expected);
  for (const auto& e : cut) {
    CHECK(e.timestamp - t0 >= 500000);
    CHECK(e.timestamp - t0 < 1500000);
  }

  const CopyResult f = filterLog(kOldSample, filter_path, "BASE_(LASER|ODOM)");
  std::map<std::string, int64_t> want;
  for (const auto& e : all)
    if (e.channel == "BASE_LASER" || e.channel == "BASE_ODOM") ++want[e.channel];
  std::map<std::string, int64_t> got;
  for (const auto& e : readAll(filter_path)) ++got[e.channel];
  CHECK(got == want);
  CHECK(f.written == want["BASE_LASER"] + want["BASE_ODOM"]);
  CHECK_THROWS_AS(filterLog(kOldSample, filter_path, "BASE_(", {}), std::invalid_argument);
  CHECK_THROWS_AS(cutLog(kOldSample, cut_path, 3.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(cutLog(cut_path, cut_path, 0.0, 1.0), std::runtime_error);
  fs::remove(cut_path);
  fs::remove(filter_path);
}

TEST_CASE("check finds a capture removed from a session's log", "[logtool]") {
  const std::string whole = makeSession("whole", 6, {});
  const LogCheck ok = checkLog(whole + "/session.lcmlog", {whole, ""});
  CHECK(ok.ok());
  CHECK(ok.captures_indexed == 6);
  CHECK(ok.captures_in_log == 6);

  const std::string lossy = makeSession("lossy", 6, {3});
  const LogCheck c = checkLog(lossy + "/session.lcmlog", {lossy, ""});
  CHECK_FALSE(c.ok());
  CHECK(c.captures_in_log == 5);
  CHECK(c.missing_capture_ids == std::vector<int64_t>{3});
  CHECK(c.undecodable.empty());
  CHECK(c.time_back == 0);

  CHECK_THROWS_AS(checkLog(lossy + "/session.lcmlog", {tempPath("no_session"), ""}),
                  std::runtime_error);
  fs::remove_all(whole);
  fs::remove_all(lossy);
}

TEST_CASE("check finds undecodable events and time going back and nothing in the samples",
          "[logtool]") {
  CHECK(checkLog(kOldSample, {}).ok());
  CHECK(checkLog(kSample, {}).ok());
  const std::string path = tempPath("bad.lcmlog");
  {
    lcm::LogFile log(path, "w");
    tether::odometry_t o{};
    writeEvent(log, "EXPLORER_ODOM", o, 2000000);
    writeEvent(log, "BASE_LASER", o, 2100000);     // odometry where a scan belongs
    writeEvent(log, "EXPLORER_ODOM", o, 1500000);  // 0.6 s back
    writeEvent(log, "SOMEONE_ELSE", o, 2200000);   // another program's channel
    o.pose.x = std::nan("");
    writeEvent(log, "BASE_ODOM", o, 2300000);  // decodes, fails the subscribers' check
  }
  const LogCheck c = checkLog(path, {});
  CHECK_FALSE(c.ok());
  CHECK(c.events == 5);
  CHECK(c.undecodable == std::map<std::string, int64_t>{{"BASE_LASER", 1}});
  CHECK(c.invalid == std::map<std::string, int64_t>{{"BASE_ODOM", 1}});
  CHECK(c.foreign == std::map<std::string, int64_t>{{"SOMEONE_ELSE", 1}});
  CHECK(c.time_back == 1);
  CHECK(c.first_time_back_event == 2);
  CHECK(c.largest_step_back_us == 600000);
  // Within the tolerance a step back is a logger's jitter, no problem.
  LogCheckOptions lenient;
  lenient.time_tolerance_s = 1.0;
  const LogCheck j = checkLog(path, lenient);
  CHECK(j.time_back == 0);
  CHECK(j.time_jitter == 1);
  fs::remove(path);
}

TEST_CASE("tether-log info --json and check's exit status and errors naming the file",
          "[logtool][program]") {
  std::string out;
  REQUIRE(run("info --json " + kSample, &out) == 0);
  const auto j = nlohmann::json::parse(out);
  CHECK(j.at("events").get<int64_t>() == static_cast<int64_t>(readAll(kSample).size()));
  CHECK(j.at("file_bytes").get<int64_t>() == static_cast<int64_t>(fs::file_size(kSample)));
  REQUIRE(run("info " + kSample, &out) == 0);
  CHECK(out.find("BASE_LASER") != std::string::npos);
  CHECK(out.find("laser_scan_t") != std::string::npos);

  const std::string lossy = makeSession("lossy_program", 4, {1, 2});
  REQUIRE(run("check --json --session " + lossy + " " + lossy + "/session.lcmlog", &out) == 1);
  CHECK(nlohmann::json::parse(out).at("captures").at("missing_ids") ==
        nlohmann::json::array({1, 2}));
  CHECK(run("check " + lossy + "/session.lcmlog") == 0);  // without the session: nothing wrong
  fs::remove_all(lossy);

  const std::string missing = tempPath("no_such.lcmlog");
  const std::string err = tempPath("stderr.txt");
  CHECK(run("info " + missing + " 2> " + err) == 2);
  std::ifstream f(err);
  std::stringstream s;
  s << f.rdbuf();
  CHECK(s.str().find(missing) != std::string::npos);
}
