#pragma once
// One direction of a lossy radio link, as a pure queue: messages are offered with the time they
// arrived and come out, when due, lost, late, twice or overtaken as FaultParams say. Whole
// messages only (a lost UDP fragment loses the whole message). No LCM: the relay process feeds
// it, tests measure it.

#include <cstdint>
#include <map>
#include <optional>
#include <queue>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "relay/fault_params.h"

namespace tether::relay {

struct Datagram {
  std::string channel;
  std::vector<uint8_t> data;
};

// What the link did, counted per message offered (a duplicate is one message delivered twice).
struct LinkCounts {
  int64_t offered = 0;
  int64_t passed = 0;          // on a channel without faults, forwarded as it came
  int64_t forwarded = 0;       // delivered at least once (passed ones included)
  int64_t lost = 0;            // lost at random
  int64_t lost_in_outage = 0;  // lost in the burst outage
  int64_t duplicated = 0;
  int64_t reordered = 0;  // overtaken by a later message
  int64_t delayed = 0;    // held back by a delay > 0
  double delay_sum_s = 0.0;
  std::map<std::string, int64_t> offered_by_channel;
  std::map<std::string, int64_t> lost_by_channel;  // at random and in the outage
};

class FaultyLink {
 public:
  // Throws std::invalid_argument as validateFaultParams does.
  explicit FaultyLink(const FaultParams& params);

  // A message arrived at `now_s` (seconds since the link started).
  void offer(Datagram message, double now_s);
  // Messages due at `now_s`, in the order they arrive at the other end.
  std::vector<Datagram> takeDue(double now_s);
  // When the next message is due; nothing when none is waiting.
  std::optional<double> nextDue() const;
  const LinkCounts& counts() const { return counts_; }

  // A held message overtaken by no later one comes out after this long anyway.
  static constexpr double kMaxHoldS = 0.2;

 private:
  struct Pending {
    double due_s;
    uint64_t seq;  // ties in arrival order
    Datagram message;
    bool operator>(const Pending& o) const {
      return due_s != o.due_s ? due_s > o.due_s : seq > o.seq;
    }
  };
  double drawDelay();
  void schedule(Datagram message, double due_s);
  void releaseHeld(double after_due_s);

  FaultParams p_;
  std::regex channels_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> queue_;
  std::optional<Pending> held_;  // waiting to be overtaken (reorder)
  double held_since_s_ = 0.0;
  uint64_t seq_ = 0;
  LinkCounts counts_;
};

}  // namespace tether::relay
