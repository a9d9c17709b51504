// tether-flood: a hostile host on the LAN. Publishes on tether's channels, at a steady rate,
// messages no process may act on (relay/hostile_traffic.h: random bytes, another type's
// messages, well-formed messages with absurd values), for a duration or until SIGINT /
// SIGTERM, then prints what it sent by kind, variant and channel as one JSON line on stdout.
// tether-session --flood RATE runs it beside a session.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "common/lcm_node.h"
#include "common/shutdown_signal.h"
#include "relay/hostile_traffic.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Sent {
  int64_t messages = 0, bytes = 0;
  std::map<std::string, int64_t> by_kind, by_what, by_channel;
  void add(const tether::relay::HostileMessage& m) {
    ++messages;
    bytes += static_cast<int64_t>(m.bytes.size());
    ++by_kind[tether::relay::hostileKindName(m.kind)];
    ++by_what[m.what];
    ++by_channel[m.channel];
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-flood: a hostile host on the LAN. Publishes on every tether channel (or those "
      "--channels matches) random bytes, well-formed messages of another type, and well-formed "
      "messages of the channel's own type with absurd values (time 0, -1 or 2^62; NaN, inf, "
      "1e308; array counts patched negative or huge; now and then a 10 MB string). Every "
      "process must reject and count them. At exit (--duration, Ctrl-C, SIGTERM) prints what it "
      "sent by kind as one JSON line on stdout."};
  std::string url, prefix, channels = ".*", kinds = "random,foreign,absurd";
  double rate = 500.0, duration = 0.0;
  uint64_t seed = 1;
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL or the udpm default)");
  app.add_option("--prefix", prefix, "Prefix of every channel name (as the processes' --prefix)");
  app.add_option("--rate", rate, "Messages per second, in all")
      ->check(CLI::Range(0.1, 2000.0))
      ->capture_default_str();
  app.add_option("--duration", duration, "Seconds to flood (0: until Ctrl-C or SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--channels", channels,
                 "Channels to flood: ECMAScript regex over the name without the prefix")
      ->capture_default_str();
  app.add_option("--seed", seed, "Random seed: the same seed sends the same messages")
      ->capture_default_str();
  app.add_option("--kinds", kinds, "Kinds of message, comma separated: random, foreign, absurd")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  tether::relay::HostileParams p;
  p.seed = seed;
  try {
    p.channels = tether::relay::channelsMatching(channels);
    p.kinds = tether::relay::parseHostileKinds(kinds);
  } catch (const std::invalid_argument& e) {
    std::cerr << "tether-flood: " << e.what() << "\n";
    return 2;
  }
  tether::relay::HostileTraffic traffic(p);
  lcm::LCM lcm(tether::common::resolveLcmUrl(url));
  if (!lcm.good()) {
    std::cerr << "tether-flood: LCM cannot start on " << url << "\n";
    return 2;
  }
  tether::common::installShutdownHandlers();
  std::cerr << "tether-flood: flooding " << p.channels.size() << " channels at " << rate
            << " Hz with " << kinds << ", seed " << seed << ", prefix '" << prefix << "'"
            << std::endl;

  Sent sent;
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto due = t0;
  while (!tether::common::shutdownRequested()) {
    const auto now = Clock::now();
    if (duration > 0 && now - t0 >= std::chrono::duration<double>(duration)) break;
    if (now < due) {
      std::this_thread::sleep_until(due);
      continue;
    }
    const tether::relay::HostileMessage m = traffic.next();
    lcm.publish(prefix + m.channel, m.bytes.data(), static_cast<unsigned>(m.bytes.size()));
    sent.add(m);
    // A steady rate; after a stall (a 10 MB message) at most a second's worth is made up.
    due = std::max(due + std::chrono::duration_cast<Clock::duration>(period),
                   now - std::chrono::seconds(1));
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const nlohmann::json out = {{"sent", sent.messages},
                              {"bytes", sent.bytes},
                              {"by_kind", sent.by_kind},
                              {"by_what", sent.by_what},
                              {"by_channel", sent.by_channel},
                              {"rate_hz", rate},
                              {"achieved_hz", wall > 0 ? sent.messages / wall : 0.0},
                              {"seed", seed},
                              {"wall_s", wall}};
  std::cout << out.dump() << std::endl;
  std::cerr << "tether-flood: sent " << sent.messages << " messages in " << wall << " s\n";
  return 0;
}
