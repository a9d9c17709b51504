#pragma once
// What a lossy radio link does to the messages crossing it: the parameters of tether-relay and
// of tether-session --faults FILE.yaml. Plain values; checked here so that the relay and the
// launcher refuse the same mistakes with the same words.

#include <cstdint>
#include <string>

namespace tether::relay {

// No message crosses in [start_s, start_s + duration_s) (seconds since the relay started).
struct BurstOutage {
  double duration_s = 0.0;
  double start_s = 0.0;
  bool active() const { return duration_s > 0.0; }
  bool covers(double t) const { return active() && t >= start_s && t < start_s + duration_s; }
};

struct FaultParams {
  double loss = 0.0;       // probability that a whole message is lost
  BurstOutage outage;      // every faulty message lost within the window
  double delay_ms = 0.0;   // mean delay
  double jitter_ms = 0.0;  // standard deviation of the delay (normal, clamped at 0)
  double duplicate = 0.0;  // probability that a message arrives twice
  // Probability that a message is overtaken by the next one: it is held until the next message
  // has gone out (at most FaultyLink::kMaxHoldS when none follows). One message is held at a
  // time, so the share of messages overtaken is reorder / (1 + reorder).
  double reorder = 0.0;
  uint64_t seed = 1;
  std::string channels = ".*";  // channels that suffer the faults (ECMAScript regex, whole name)
};

// "S@T": an outage of S seconds starting T seconds after the relay started. Throws
// std::invalid_argument naming the text when it is not two non-negative numbers.
BurstOutage parseBurstOutage(const std::string& text);
// "S@T" again, for command lines and summaries.
std::string formatBurstOutage(const BurstOutage& o);
// The faults with their times (outage, delay, jitter) on the wall clock, when they are given in
// the time of a simulation running `time_scale` times faster than the wall clock (tether-sim
// --speed): a 5 s outage of the robots' radio lasts 5 / speed wall seconds. Throws
// std::invalid_argument unless time_scale > 0.
FaultParams onWallClock(const FaultParams& p, double time_scale);
// Throws std::invalid_argument naming the field and value when a value is out of range
// (probabilities in [0, 1], times >= 0) or the channel regex does not compile.
void validateFaultParams(const FaultParams& p);

// FILE.yaml with the keys loss, burst_outage ("S@T"), delay_ms, jitter_ms, duplicate, reorder,
// seed, channels (all optional; absent keys keep `defaults`). Throws common::ParamError naming
// the file, the key and the value on a bad or unknown key.
FaultParams readFaultsFile(const std::string& path, const FaultParams& defaults = {});

}  // namespace tether::relay
