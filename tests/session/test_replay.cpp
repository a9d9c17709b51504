// Replays of the sample session logs in logs/: the base's trackers re-run on the recorded raw
// sensor channels reproduce the recorded TRACKER messages, reading the log directly (today's log
// and one recorded with the float laser scans of before) and when lcm-logplayer publishes it to a
// live tether-base.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <thread>

#include "common/lcm_node.h"
#include "tether/tracker_t.hpp"

namespace fs = std::filesystem;

namespace {
const std::string kSample = std::string(TETHER_SOURCE_DIR) + "/logs/sample_tiny.lcmlog";
const std::string kOldSample =
    std::string(TETHER_SOURCE_DIR) + "/logs/sample_tiny_laser_f32.lcmlog";
const std::string kBin = std::string(TETHER_BINARY_DIR) + "/bin";

std::map<int64_t, tether::tracker_t> trackerMessages(const std::string& path) {
  lcm::LogFile log(path, "r");
  REQUIRE(log.good());
  std::map<int64_t, tether::tracker_t> out;
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != "TRACKER") continue;
    tether::tracker_t m;
    REQUIRE(m.decode(ev->data, 0, ev->datalen) == ev->datalen);
    out[m.utime] = m;
  }
  return out;
}

// Every recorded message has a re-run one for the same scan with the same result.
void checkSame(const std::map<int64_t, tether::tracker_t>& recorded,
               const std::map<int64_t, tether::tracker_t>& rerun, double min_fraction) {
  int matched = 0, valid = 0;
  for (const auto& [utime, r] : recorded) {
    auto it = rerun.find(utime);
    if (it == rerun.end()) continue;
    ++matched;
    const tether::tracker_t& q = it->second;
    CHECK(q.valid == r.valid);
    if (!r.valid || !q.valid) continue;
    ++valid;
    CHECK(std::abs(q.explorer_pose.x - r.explorer_pose.x) < 1e-6);
    CHECK(std::abs(q.explorer_pose.y - r.explorer_pose.y) < 1e-6);
    CHECK(std::abs(q.explorer_pose.theta - r.explorer_pose.theta) < 1e-6);
    CHECK(std::abs(q.rho - r.rho) < 1e-6);
  }
  INFO("recorded " << recorded.size() << ", re-run " << rerun.size() << ", matched " << matched);
  CHECK(matched >= min_fraction * recorded.size());
  CHECK(valid > 100);
}
}  // namespace

TEST_CASE("re-running the base on the sample logs reproduces their TRACKER messages", "[replay]") {
  const std::string sample = GENERATE(kSample, kOldSample);
  INFO(sample);
  REQUIRE(fs::exists(sample));
  const auto recorded = trackerMessages(sample);
  REQUIRE(recorded.size() > 150);
  const std::string out1 = (fs::temp_directory_path() / "tether_replay_1.lcmlog").string();
  const std::string out2 = (fs::temp_directory_path() / "tether_replay_2.lcmlog").string();
  for (const auto& out : {out1, out2}) {
    // The sample log was recorded with the simulator's ideal sensors.
    const std::string cmd = kBin + "/tether-base --start 0.4,1.0,0 --laser-model exact --log " +
                            sample + " --write " + out;
    REQUIRE(std::system(cmd.c_str()) == 0);
  }
  const auto a = trackerMessages(out1), b = trackerMessages(out2);
  // Deterministic: two re-runs agree exactly.
  REQUIRE(a.size() == b.size());
  for (const auto& [t, m] : a) CHECK(b.at(t).explorer_pose.x == m.explorer_pose.x);
  // The live base may have skipped a scan when it fell behind; every scan it did track agrees.
  checkSame(recorded, a, 0.95);
}

TEST_CASE("tether-base sends TRACKER's beam list only with --debug-beams", "[replay]") {
  const std::string out = (fs::temp_directory_path() / "tether_replay_beams.lcmlog").string();
  auto beamsOfValid = [&](const std::string& flag) {
    const std::string cmd = kBin + "/tether-base --start 0.4,1.0,0 --laser-model exact --log " +
                            kSample + " --write " + out + flag;
    REQUIRE(std::system(cmd.c_str()) == 0);
    int valid = 0, with_beams = 0;
    for (const auto& [t, m] : trackerMessages(out)) {
      if (!m.valid) continue;
      ++valid;
      with_beams += m.num_used >= 8 && m.num_used == static_cast<int>(m.used_beams.size());
    }
    REQUIRE(valid > 100);
    return static_cast<double>(with_beams) / valid;
  };
  CHECK(beamsOfValid("") == 0.0);
  CHECK(beamsOfValid(" --debug-beams") == 1.0);  // the tracker needs at least 8 beams
  fs::remove(out);
}

TEST_CASE("lcm-logplayer replays the sample log's sensors into a live tether-base",
          "[replay][multiprocess]") {
  REQUIRE(fs::exists(kSample));
  const auto recorded = trackerMessages(kSample);
  const std::string url = "udpm://239.255.76.67:17662?ttl=0";
  tether::common::LcmNode node(url, "");
  std::map<int64_t, tether::tracker_t> live;
  node.subscribe<tether::tracker_t>(
      "TRACKER", [&](const tether::tracker_t& m, const std::string&) { live[m.utime] = m; });
  const pid_t base = fork();
  if (base == 0) {
    const std::string exe = kBin + "/tether-base";
    execl(exe.c_str(), exe.c_str(), "--start", "0.4,1.0,0", "--laser-model", "exact", "--lcm-url",
          url.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // Only the raw sensor channels and what the base listens to; not the recorded TRACKER.
  const pid_t player = fork();
  if (player == 0) {
    execlp("lcm-logplayer", "lcm-logplayer", "-s", "1", "-e",
           "^(BASE_LASER|BASE_ODOM|EXPLORER_POSE|RELOCATION)$",
           ("--lcm-url=" + tether::common::resolveLcmUrl(url)).c_str(), kSample.c_str(),
           static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (waitpid(player, &status, WNOHANG) == 0 && std::chrono::steady_clock::now() < until)
    node.handle(50);
  for (int i = 0; i < 20; ++i) node.handle(50);
  kill(base, SIGTERM);
  waitpid(base, &status, 0);
  // A live base skips scans when it falls behind (a loaded machine): most must arrive, and every
  // one that does must agree with the recording.
  checkSame(recorded, live, 0.5);
}
