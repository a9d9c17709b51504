#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"

using tether::common::LcmNode;

TEST_CASE("publish and subscribe round trip over memq", "[lcm]") {
  LcmNode node("memq://", "T1_");
  int received = 0;
  double got_x = 0.0;
  node.subscribe<tether::odometry_t>("ODOM",
                                     [&](const tether::odometry_t& m, const std::string& ch) {
                                       ++received;
                                       got_x = m.pose.x;
                                       CHECK(ch == "T1_ODOM");
                                     });
  tether::odometry_t m{};
  m.utime = 5;
  m.pose.x = 1.25;
  node.publish("ODOM", m);
  for (int i = 0; i < 10 && received == 0; ++i) node.handle(50);
  CHECK(received == 1);
  CHECK(got_x == 1.25);
}

TEST_CASE("undecodable and invalid messages are counted, not delivered", "[lcm]") {
  LcmNode node("memq://", "");
  int received = 0;
  node.subscribe<tether::odometry_t>(
      "ODOM", [&](const tether::odometry_t&, const std::string&) { ++received; },
      tether::common::validateMessage<tether::odometry_t>);
  const char junk[5] = {1, 2, 3, 4, 5};
  node.lcm().publish("ODOM", junk, sizeof junk);
  tether::odometry_t bad{};
  bad.pose.x = std::nan("");
  node.publish("ODOM", bad);
  for (int i = 0; i < 5; ++i) node.handle(20);
  CHECK(received == 0);
  CHECK(node.decodeErrors().at("ODOM") == 1);
  CHECK(node.invalidMessages().at("ODOM") == 1);
  CHECK(node.badMessageCount() == 2);
}

TEST_CASE("a forged body with the right fingerprint and a huge count is counted, not fatal",
          "[lcm]") {
  LcmNode node("memq://", "");
  int received = 0, thrown = 0;
  node.subscribe<tether::laser_scan_t>(
      "SCAN", [&](const tether::laser_scan_t&, const std::string&) { ++received; });
  node.subscribe<tether::odometry_t>("ODOM", [&](const tether::odometry_t&, const std::string&) {
    ++thrown;
    throw std::invalid_argument("absurd odometry");
  });
  // The type's fingerprint, then utime and the four floats, then num_ranges = -2^31 + 1.
  tether::laser_scan_t scan{};
  scan.num_ranges = 0;
  std::vector<uint8_t> buf(scan.getEncodedSize());
  scan.encode(buf.data(), 0, static_cast<int>(buf.size()));
  const std::size_t count_at = buf.size() - 4;
  for (std::size_t k = 0; k < 4; ++k) buf[count_at + k] = k == 0 ? 0x80 : (k == 3 ? 0x01 : 0x00);
  buf.resize(buf.size() + 64, 0xff);
  node.lcm().publish("SCAN", buf.data(), static_cast<unsigned>(buf.size()));
  node.publish("ODOM", tether::odometry_t{});
  for (int i = 0; i < 5; ++i) node.handle(20);
  CHECK(received == 0);
  CHECK(node.decodeErrors().at("SCAN") == 1);
  CHECK(thrown == 1);
  CHECK(node.invalidMessages().at("ODOM") == 1);
  CHECK(node.lastError().find("absurd odometry") != std::string::npos);
}

TEST_CASE("a message crosses two processes over udpm", "[lcm][multiprocess]") {
  // A port unique to this test; the echo program answers every PING with a PONG.
  const std::string url = "udpm://239.255.76.67:17601?ttl=0";
  LcmNode node(url, "");
  int pongs = 0;
  node.subscribe<tether::odometry_t>("PONG", [&](const tether::odometry_t& m, const std::string&) {
    if (m.pose.x == 42.0) ++pongs;
  });
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    const std::string exe = std::string(TETHER_BINARY_DIR) + "/bin/tether-test-lcm-echo";
    execl(exe.c_str(), exe.c_str(), url.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  tether::odometry_t m{};
  m.pose.x = 42.0;
  const auto start = std::chrono::steady_clock::now();
  while (pongs == 0 && std::chrono::steady_clock::now() - start < std::chrono::seconds(10)) {
    node.publish("PING", m);  // repeated until the child has subscribed
    node.handle(100);
  }
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  CHECK(pongs >= 1);
}
