// tether-relay as a process between two udpm buses: what crosses, at what rate and delay, and
// that nothing it publishes crosses back (LCM hands a process its own publications).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/lcm_node.h"

namespace {

const std::string kExe = std::string(TETHER_BINARY_DIR) + "/bin/tether-relay";
// Ports unique to this process: ctest runs the test cases of this file side by side.
const int kPortA = 20000 + 2 * static_cast<int>(getpid() % 15000);
const std::string kUrlA = "udpm://239.255.76.67:" + std::to_string(kPortA) + "?ttl=0";
const std::string kUrlB = "udpm://239.255.76.67:" + std::to_string(kPortA + 1) + "?ttl=0";

pid_t spawnRelay(std::vector<std::string> args, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) ||
        !std::freopen((out + ".err").c_str(), "w", stderr))
      _exit(126);
    args.insert(args.begin(), {kExe, "--from", kUrlA, "--to", kUrlB});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(kExe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

nlohmann::json stopRelay(pid_t pid, const std::string& out) {
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  return nlohmann::json::parse(line);
}

int64_t nowUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Counts PING messages and their latency (the payload is the send time, steady clock, us).
struct Counter {
  int n = 0;
  double latency_sum_s = 0.0;
  void onMessage(const lcm::ReceiveBuffer* rb, const std::string&) {
    int64_t sent = 0;
    REQUIRE(rb->data_size == sizeof sent);
    std::memcpy(&sent, rb->data, sizeof sent);
    ++n;
    latency_sum_s += (nowUs() - sent) * 1e-6;
  }
};

void pump(lcm::LCM& a, lcm::LCM& b, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    a.handleTimeout(1);
    b.handleTimeout(1);
  }
}

// Publishes n PINGs on `from` at about 1 kHz, handling both buses meanwhile.
void publishPings(lcm::LCM& from, lcm::LCM& other, int n) {
  for (int i = 0; i < n; ++i) {
    const int64_t t = nowUs();
    from.publish("PING", &t, sizeof t);
    pump(from, other, 0.001);
  }
}

}  // namespace

TEST_CASE("tether-relay loses the share asked for, counts it and never loops",
          "[relay][multiprocess]") {
  lcm::LCM a(tether::common::resolveLcmUrl(kUrlA)), b(tether::common::resolveLcmUrl(kUrlB));
  REQUIRE(a.good());
  REQUIRE(b.good());
  Counter on_a, on_b;
  a.subscribe("PING", &Counter::onMessage, &on_a);
  b.subscribe("PING", &Counter::onMessage, &on_b);
  const std::string out =
      (std::filesystem::temp_directory_path() / "tether_relay_loss.json").string();
  const pid_t pid = spawnRelay({"--loss", "0.2", "--seed", "5"}, out);
  pump(a, b, 1.0);  // the relay subscribes
  const int n = 2000;
  publishPings(a, b, n);
  pump(a, b, 0.5);
  const auto j = stopRelay(pid, out);
  INFO(j.dump(2));
  const auto& ab = j["a_to_b"];
  // Every PING reached the relay (loopback multicast with large buffers loses none).
  CHECK(ab["offered"] == n);
  CHECK(ab["lost"].get<int>() + ab["forwarded"].get<int>() == n);
  CHECK(std::abs(ab["lost"].get<int>() - 0.2 * n) < 4 * std::sqrt(n * 0.2 * 0.8));
  CHECK(on_b.n == ab["forwarded"].get<int>());
  // Its publications on B came back to it and were not sent back to A.
  CHECK(ab["echoes_skipped"] == ab["forwarded"]);
  CHECK(j["b_to_a"]["offered"] == 0);
  CHECK(on_a.n == n);  // A saw its own PINGs only
}

TEST_CASE("tether-relay delays by the mean asked for, in both directions",
          "[relay][multiprocess]") {
  lcm::LCM a(tether::common::resolveLcmUrl(kUrlA)), b(tether::common::resolveLcmUrl(kUrlB));
  Counter on_a, on_b;
  a.subscribe("PING", &Counter::onMessage, &on_a);
  b.subscribe("PING", &Counter::onMessage, &on_b);
  const std::string out =
      (std::filesystem::temp_directory_path() / "tether_relay_delay.json").string();
  const pid_t pid = spawnRelay({"--delay-ms", "50", "--jitter-ms", "5"}, out);
  pump(a, b, 1.0);
  const int n = 300;
  publishPings(b, a, n);  // B to A this time
  pump(a, b, 0.5);
  const auto j = stopRelay(pid, out);
  INFO(j.dump(2));
  REQUIRE(on_a.n == n);
  CHECK(j["b_to_a"]["delayed"] == n);
  // 50 ms +- 5 / sqrt(300), plus the scheduling of two processes on a loaded host.
  CHECK(on_a.latency_sum_s / n * 1e3 == Approx(50.0).margin(4.0));
  CHECK(on_a.latency_sum_s / n * 1e3 > 49.0);
  CHECK(j["b_to_a"]["mean_delay_ms"].get<double>() == Approx(50.0).margin(1.5));
  CHECK(on_b.n == n);  // B saw its own only
}

TEST_CASE("tether-relay carries only the channels of --carry", "[relay][multiprocess]") {
  lcm::LCM a(tether::common::resolveLcmUrl(kUrlA)), b(tether::common::resolveLcmUrl(kUrlB));
  Counter ping_on_b, pong_on_b;
  b.subscribe("PING", &Counter::onMessage, &ping_on_b);
  b.subscribe("PONG", &Counter::onMessage, &pong_on_b);
  const std::string out =
      (std::filesystem::temp_directory_path() / "tether_relay_carry.json").string();
  const pid_t pid = spawnRelay({"--carry", "PING"}, out);
  pump(a, b, 1.0);
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const int64_t t = nowUs();
    a.publish("PING", &t, sizeof t);
    a.publish("PONG", &t, sizeof t);
    pump(a, b, 0.001);
  }
  pump(a, b, 0.5);
  const auto j = stopRelay(pid, out);
  INFO(j.dump(2));
  CHECK(ping_on_b.n == n);
  CHECK(pong_on_b.n == 0);
  CHECK(j["a_to_b"]["offered"] == n);  // PONG was never offered to the link
}
