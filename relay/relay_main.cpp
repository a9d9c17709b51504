// tether-relay: the radio link between two LCM buses. Every message published on bus A on a
// channel it carries (--carry) is republished on bus B and every such message on B on A, through
// one FaultyLink per direction (loss, a burst outage, delay and jitter, duplicates, reordering).
// Its own publications come back to it on multicast; an EchoFilter per bus keeps them from crossing
// back. At exit (SIGINT, SIGTERM) it prints what it did as one JSON line on stdout.
#include <sys/select.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "common/lcm_node.h"
#include "common/shutdown_signal.h"
#include "relay/echo_filter.h"
#include "relay/faulty_link.h"

namespace {

using tether::relay::Datagram;
using tether::relay::EchoFilter;
using tether::relay::FaultyLink;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One bus as the relay sees it: what arrives on a carried channel goes into `out` (the link
// towards the other bus) unless it is the relay's own publication coming back.
struct BusSide {
  lcm::LCM lcm;
  EchoFilter echoes;
  FaultyLink* out = nullptr;
  std::chrono::steady_clock::time_point t0;
  const std::regex* carry = nullptr;
  std::map<std::string, bool> carried;  // carry's verdict by channel, once per channel
  int64_t echoes_skipped = 0;

  BusSide(const std::string& url, FaultyLink* link, std::chrono::steady_clock::time_point start,
          const std::regex* carried_channels)
      : lcm(url), out(link), t0(start), carry(carried_channels) {}
  bool carries(const std::string& channel) {
    auto it = carried.find(channel);
    if (it == carried.end()) it = carried.emplace(channel, std::regex_match(channel, *carry)).first;
    return it->second;
  }
  void onMessage(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    if (channel == "LCM_SELF_TEST") return;  // each bus's own start-up check, not traffic
    if (!carries(channel)) return;
    const auto* d = static_cast<const uint8_t*>(rb->data);
    const double now = secondsSince(t0);
    if (echoes.isEcho(channel, d, rb->data_size, now)) {
      ++echoes_skipped;
      return;
    }
    out->offer(Datagram{channel, std::vector<uint8_t>(d, d + rb->data_size)}, now);
  }
  void publish(const std::vector<Datagram>& due) {
    const double now = secondsSince(t0);
    for (const auto& m : due) {
      echoes.remember(m.channel, m.data.data(), m.data.size(), now);
      lcm.publish(m.channel, m.data.data(), static_cast<unsigned>(m.data.size()));
    }
  }
};

// Delays are reported in the faults' time (simulated when --time-scale is given).
nlohmann::json countsJson(const FaultyLink& link, int64_t echoes, double time_scale) {
  const auto& c = link.counts();
  const int64_t faulty = c.forwarded - c.passed;
  return {{"offered", c.offered},
          {"forwarded", c.forwarded},
          {"passed", c.passed},
          {"lost", c.lost},
          {"lost_in_outage", c.lost_in_outage},
          {"duplicated", c.duplicated},
          {"reordered", c.reordered},
          {"delayed", c.delayed},
          {"mean_delay_ms", faulty > 0 ? 1e3 * time_scale * c.delay_sum_s / faulty : 0.0},
          {"echoes_skipped", echoes},
          {"offered_by_channel", c.offered_by_channel},
          {"lost_by_channel", c.lost_by_channel}};
}

// Waits until a bus has a message or the next delayed one is due (at most 100 ms).
void waitForWork(int fd_a, int fd_b, std::optional<double> due_in_s) {
  double wait_s = 0.1;
  if (due_in_s) wait_s = std::clamp(*due_in_s, 0.0, wait_s);
  fd_set fds;
  FD_ZERO(&fds);
  FD_SET(fd_a, &fds);
  FD_SET(fd_b, &fds);
  timeval tv{0, static_cast<suseconds_t>(wait_s * 1e6)};
  ::select(std::max(fd_a, fd_b) + 1, &fds, nullptr, nullptr, &tv);
}

void printProgress(const FaultyLink& a_to_b, const FaultyLink& b_to_a) {
  const auto& ab = a_to_b.counts();
  const auto& ba = b_to_a.counts();
  std::cerr << "tether-relay: A->B " << ab.forwarded << " forwarded, "
            << ab.lost + ab.lost_in_outage << " lost; B->A " << ba.forwarded << " forwarded, "
            << ba.lost + ba.lost_in_outage << " lost" << std::endl;
}

std::optional<double> earliest(std::optional<double> a, std::optional<double> b) {
  if (!a) return b;
  if (!b) return a;
  return std::min(*a, *b);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-relay: the radio link between two LCM buses. Republishes every message of bus A "
      "on bus B and of B on A (never its own publications back), with faults on the channels "
      "that match --channels: whole messages lost at random or in a burst outage, delayed with "
      "jitter, duplicated, reordered. At exit (Ctrl-C, SIGTERM) prints its counts per "
      "direction as one JSON line on stdout."};
  std::string url_a, url_b, outage, carry_text = ".*";
  tether::relay::FaultParams p;
  app.add_option("--from", url_a, "LCM URL of bus A")->required();
  app.add_option("--to", url_b, "LCM URL of bus B")->required();
  app.add_option("--carry", carry_text,
                 "Channels the link carries at all (ECMAScript regex over the whole name); the "
                 "others stay on their bus")
      ->capture_default_str();
  app.add_option("--channels", p.channels,
                 "Channels that suffer the faults (ECMAScript regex over the whole name); the "
                 "others cross unharmed")
      ->capture_default_str();
  app.add_option("--loss", p.loss, "Probability that a message is lost")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--burst-outage", outage,
                 "S@T: nothing crosses for S seconds from T seconds after the relay started");
  app.add_option("--delay-ms", p.delay_ms, "Mean delay, ms")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--jitter-ms", p.jitter_ms,
                 "Standard deviation of the delay (normal, clamped at 0), ms")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--duplicate", p.duplicate, "Probability that a message arrives twice")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--reorder", p.reorder,
                 "Probability that a message is held until the next one has overtaken it")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--seed", p.seed, "Random seed (B to A uses seed + 1)")->capture_default_str();
  double time_scale = 1.0;
  app.add_option("--time-scale", time_scale,
                 "The buses carry a simulation running this many times faster than the wall "
                 "clock (tether-sim --speed): outage, delay and jitter are simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<FaultyLink> a_to_b, b_to_a;
  std::regex carry;
  try {
    carry = std::regex(carry_text);
  } catch (const std::regex_error& e) {
    std::cerr << "tether-relay: --carry '" << carry_text << "' is no regex: " << e.what() << "\n";
    return 2;
  }
  try {
    if (!outage.empty()) p.outage = tether::relay::parseBurstOutage(outage);
    const tether::relay::FaultParams wall = tether::relay::onWallClock(p, time_scale);
    a_to_b = std::make_unique<FaultyLink>(wall);
    tether::relay::FaultParams back = wall;
    back.seed = p.seed + 1;
    b_to_a = std::make_unique<FaultyLink>(back);
  } catch (const std::invalid_argument& e) {
    std::cerr << "tether-relay: " << e.what() << "\n";
    return 2;
  }
  const auto t0 = std::chrono::steady_clock::now();
  BusSide a(tether::common::resolveLcmUrl(url_a), a_to_b.get(), t0, &carry);
  BusSide b(tether::common::resolveLcmUrl(url_b), b_to_a.get(), t0, &carry);
  if (!a.lcm.good() || !b.lcm.good()) {
    std::cerr << "tether-relay: LCM cannot start on " << (a.lcm.good() ? url_b : url_a) << "\n";
    return 2;
  }
  a.lcm.subscribe(".*", &BusSide::onMessage, &a);
  b.lcm.subscribe(".*", &BusSide::onMessage, &b);
  tether::common::installShutdownHandlers();
  std::cerr << "tether-relay: " << url_a << " <-> " << url_b << ", loss " << p.loss
            << (p.outage.active() ? ", outage " + tether::relay::formatBurstOutage(p.outage) : "")
            << ", delay " << p.delay_ms << " ms +- " << p.jitter_ms << ", duplicate " << p.duplicate
            << ", reorder " << p.reorder << ", seed " << p.seed << ", channels " << p.channels
            << (carry_text != ".*" ? ", carrying " + carry_text : "")
            << (time_scale != 1.0
                    ? ", times x1/" + std::to_string(time_scale) + " on the wall clock"
                    : "")
            << "\n";

  const int fd_a = a.lcm.getFileno(), fd_b = b.lcm.getFileno();
  double last_progress = 0.0;
  while (!tether::common::shutdownRequested()) {
    const double now = secondsSince(t0);
    if (now - last_progress >= 10.0) {
      last_progress = now;
      printProgress(*a_to_b, *b_to_a);
    }
    const auto due = earliest(a_to_b->nextDue(), b_to_a->nextDue());
    waitForWork(fd_a, fd_b, due ? std::optional<double>(*due - now) : std::nullopt);
    // Everything waiting on either bus, then what is due.
    while (a.lcm.handleTimeout(0) > 0) {
    }
    while (b.lcm.handleTimeout(0) > 0) {
    }
    const double t = secondsSince(t0);
    b.publish(a_to_b->takeDue(t));
    a.publish(b_to_a->takeDue(t));
  }
  const nlohmann::json counts = {{"a_to_b", countsJson(*a_to_b, b.echoes_skipped, time_scale)},
                                 {"b_to_a", countsJson(*b_to_a, a.echoes_skipped, time_scale)},
                                 {"seed", p.seed},
                                 {"time_scale", time_scale},
                                 {"wall_s", secondsSince(t0)}};
  std::cout << counts.dump() << std::endl;
  printProgress(*a_to_b, *b_to_a);
  return 0;
}
