#pragma once
// Loop guard of a relay on multicast: LCM hands a process its own publications, so a message the
// relay published on a bus comes back to it from that bus and would be sent back across. The
// filter remembers what was published (channel and payload, as a 64-bit hash) for a while and
// recognises it once when it comes back. No LCM.

#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

namespace tether::relay {

class EchoFilter {
 public:
  // What was published is recognised for `memory_s` seconds.
  explicit EchoFilter(double memory_s = 5.0) : memory_s_(memory_s) {}

  // The relay published this at `now_s`.
  void remember(const std::string& channel, const uint8_t* data, std::size_t size, double now_s);
  // True (and forgotten) if this is one the relay published within memory_s; false for a
  // message someone else published.
  bool isEcho(const std::string& channel, const uint8_t* data, std::size_t size, double now_s);
  // Publications not yet back and not yet forgotten.
  std::size_t waiting() const;

  static uint64_t hash(const std::string& channel, const uint8_t* data, std::size_t size);

 private:
  void expire(double now_s);
  double memory_s_;
  std::deque<std::pair<double, uint64_t>> by_time_;
  // Per hash: when the copies not yet back were published, oldest first.
  std::unordered_map<uint64_t, std::deque<double>> waiting_;
};

}  // namespace tether::relay
