// The fault model's statistics: loss within binomial tolerance, delay mean and spread, the
// outage window to the message, duplicates and reordering as counted and as delivered.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numeric>

#include "relay/faulty_link.h"

using tether::relay::Datagram;
using tether::relay::FaultParams;
using tether::relay::FaultyLink;

namespace {

// Message i carries its index, so that what comes out can be traced to what went in.
Datagram numbered(int i, const std::string& channel = "EXPLORER_ODOM") {
  Datagram d;
  d.channel = channel;
  for (int k = 0; k < 4; ++k) d.data.push_back(static_cast<uint8_t>((i >> (8 * k)) & 0xff));
  return d;
}
int numberOf(const Datagram& d) {
  int i = 0;
  for (int k = 0; k < 4; ++k) i |= d.data[k] << (8 * k);
  return i;
}

// Offers n messages every `period_s` and drains the link; returns (index, arrival time).
std::vector<std::pair<int, double>> run(FaultyLink& link, int n, double period_s) {
  std::vector<std::pair<int, double>> out;
  for (int i = 0; i < n; ++i) {
    const double t = i * period_s;
    for (auto& d : link.takeDue(t)) out.push_back({numberOf(d), t});
    link.offer(numbered(i), t);
    for (auto& d : link.takeDue(t)) out.push_back({numberOf(d), t});
  }
  for (double t = n * period_s; link.nextDue(); t += period_s)
    for (auto& d : link.takeDue(t)) out.push_back({numberOf(d), t});
  return out;
}

}  // namespace

TEST_CASE("loss rate is within binomial tolerance of the probability", "[relay]") {
  const int n = 100000;
  for (double p : {0.01, 0.1, 0.2}) {
    FaultParams fp;
    fp.loss = p;
    fp.seed = 7;
    FaultyLink link(fp);
    const auto out = run(link, n, 0.001);
    const double sd = std::sqrt(n * p * (1 - p));
    INFO("p " << p);
    CHECK(std::abs(link.counts().lost - n * p) < 4 * sd);
    CHECK(link.counts().forwarded + link.counts().lost == n);
    CHECK(static_cast<int64_t>(out.size()) == link.counts().forwarded);
  }
}

TEST_CASE("the same seed loses the same messages, another seed others", "[relay]") {
  FaultParams fp;
  fp.loss = 0.1;
  FaultyLink a(fp), b(fp);
  fp.seed = 2;
  FaultyLink c(fp);
  const auto ra = run(a, 2000, 0.01), rb = run(b, 2000, 0.01), rc = run(c, 2000, 0.01);
  CHECK(ra == rb);
  CHECK(ra != rc);
}

TEST_CASE("delay has the mean and standard deviation asked for", "[relay]") {
  FaultParams fp;
  fp.delay_ms = 40.0;
  fp.jitter_ms = 10.0;  // 4 sigma above zero: the clamp changes nothing measurable
  FaultyLink link(fp);
  const int n = 20000;
  const double period = 0.0005;  // finer than the delays measured
  std::vector<double> delays;
  for (auto& [i, t] : run(link, n, period)) delays.push_back(t - i * period);
  REQUIRE(static_cast<int>(delays.size()) == n);
  const double mean = std::accumulate(delays.begin(), delays.end(), 0.0) / n;
  double var = 0;
  for (double d : delays) var += (d - mean) * (d - mean);
  const double sd = std::sqrt(var / (n - 1));
  // Arrival times are quantised to the period (up to 0.5 ms late, 0.25 ms on average).
  CHECK(mean * 1e3 == Approx(40.0 + 0.25).margin(4 * 10.0 / std::sqrt(n) + 0.05));
  CHECK(sd * 1e3 == Approx(10.0).margin(0.3));
  CHECK(link.counts().delayed == n);
  CHECK(link.counts().delay_sum_s / n * 1e3 == Approx(40.0).margin(4 * 10.0 / std::sqrt(n)));
}

TEST_CASE("the burst outage loses exactly the messages in its window", "[relay]") {
  FaultParams fp;
  fp.outage = tether::relay::parseBurstOutage("2.5@1");
  FaultyLink link(fp);
  const double period = 1.0 / 64;  // exact in binary: the window's edges fall on messages
  const int n = 500;
  const auto out = run(link, n, period);
  std::vector<bool> arrived(n, false);
  for (auto& [i, t] : out) arrived[i] = true;
  for (int i = 0; i < n; ++i) {
    const double t = i * period;
    INFO("message " << i << " at " << t << " s");
    CHECK(arrived[i] == !(t >= 1.0 && t < 3.5));
  }
  CHECK(link.counts().lost_in_outage == (224 - 64));
  CHECK(link.counts().lost == 0);
}

TEST_CASE("duplicates arrive twice, reordered messages after the next one", "[relay]") {
  FaultParams fp;
  fp.duplicate = 0.1;
  fp.reorder = 0.1;
  fp.seed = 3;
  FaultyLink link(fp);
  const int n = 20000;
  const auto out = run(link, n, 0.01);
  std::map<int, int> copies;
  for (auto& [i, t] : out) ++copies[i];
  int twice = 0;
  for (auto& [i, c] : copies) twice += c == 2;
  CHECK(static_cast<int>(copies.size()) == n);  // nothing lost
  CHECK(twice == link.counts().duplicated);
  CHECK(std::abs(twice - 0.1 * n) < 4 * std::sqrt(n * 0.09));
  // Out-of-order arrivals: a message arriving after a higher-numbered one.
  int late = 0, highest = -1;
  for (auto& [i, t] : out) {
    if (i < highest) ++late;
    highest = std::max(highest, i);
  }
  CHECK(late == link.counts().reordered);
  // A message is held with p = 0.1 unless one is held already: p / (1 + p) of them.
  CHECK(std::abs(late - n * 0.1 / 1.1) < 4 * std::sqrt(n * 0.09));
}

TEST_CASE("channels outside the regex cross unharmed", "[relay]") {
  FaultParams fp;
  fp.loss = 1.0;
  fp.channels = "EXPLORER_.*";
  FaultyLink link(fp);
  link.offer(numbered(1, "TRUTH"), 0.0);
  link.offer(numbered(2, "EXPLORER_CAMERA"), 0.0);
  const auto due = link.takeDue(0.0);
  REQUIRE(due.size() == 1);
  CHECK(due[0].channel == "TRUTH");
  CHECK(link.counts().passed == 1);
  CHECK(link.counts().lost == 1);
  CHECK(link.counts().offered_by_channel.at("TRUTH") == 1);
  CHECK(link.counts().lost_by_channel.at("EXPLORER_CAMERA") == 1);
  CHECK(link.counts().lost_by_channel.count("TRUTH") == 0);
}

TEST_CASE("a held message with nobody to overtake it comes out after the longest hold", "[relay]") {
  FaultParams fp;
  fp.reorder = 1.0;
  FaultyLink link(fp);
  link.offer(numbered(1), 0.0);
  CHECK(link.takeDue(0.0).empty());
  REQUIRE(link.nextDue());
  CHECK(*link.nextDue() == Approx(FaultyLink::kMaxHoldS));
  CHECK(link.takeDue(FaultyLink::kMaxHoldS).size() == 1);
  CHECK(link.counts().reordered == 0);
}
