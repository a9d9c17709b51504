#include "relay/echo_filter.h"

namespace tether::relay {

uint64_t EchoFilter::hash(const std::string& channel, const uint8_t* data, std::size_t size) {
  // FNV-1a over the channel, a separator and the payload: cheap and good enough to tell apart
  // messages that carry their own time stamps.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](uint8_t b) {
    h ^= b;
    h *= 1099511628211ull;
  };
  for (char c : channel) mix(static_cast<uint8_t>(c));
  mix(0);
  for (std::size_t i = 0; i < size; ++i) mix(data[i]);
  return h;
}

std::size_t EchoFilter::waiting() const {
  std::size_t n = 0;
  for (const auto& [h, times] : waiting_) n += times.size();
  return n;
}

void EchoFilter::expire(double now_s) {
  while (!by_time_.empty() && by_time_.front().first < now_s - memory_s_) {
    const auto [t, h] = by_time_.front();
    by_time_.pop_front();
    auto it = waiting_.find(h);
    // Already gone when its echo came back; otherwise it never came back.
    if (it == waiting_.end() || it->second.front() > t) continue;
    it->second.pop_front();
    if (it->second.empty()) waiting_.erase(it);
  }
}

void EchoFilter::remember(const std::string& channel, const uint8_t* data, std::size_t size,
                          double now_s) {
  expire(now_s);
  const uint64_t h = hash(channel, data, size);
  by_time_.emplace_back(now_s, h);
  waiting_[h].push_back(now_s);
}

bool EchoFilter::isEcho(const std::string& channel, const uint8_t* data, std::size_t size,
                        double now_s) {
  expire(now_s);
  auto it = waiting_.find(hash(channel, data, size));
  if (it == waiting_.end()) return false;
  it->second.pop_front();
  if (it->second.empty()) waiting_.erase(it);
  return true;
}

}  // namespace tether::relay
