// Suite `auth`: the cost of authenticating a command channel (common/message_auth.h): tagging
// a message before publishing and verifying it on receipt, per message, for a velocity command
// (the most frequent one) and, for scale, larger payloads.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <vector>

#include "bench/suite_registry.h"
#include "common/message_auth.h"
#include "tether/velocity_cmd_t.hpp"

namespace tether::bench {
namespace {

template <typename F>
double usPerCall(int n, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
         n;
}

nlohmann::json costFor(const common::MessageAuthenticator& auth, std::vector<uint8_t> payload,
                       int n) {
  volatile size_t sink = 0;
  const std::string channel = "EXPLORER_CMD";
  const std::vector<uint8_t> tagged = auth.tagged(channel, payload.data(), payload.size());
  nlohmann::json j;
  j["bytes"] = payload.size();
  j["tag_us"] = usPerCall(n, [&](int i) {
    payload[0] = static_cast<uint8_t>(i);
    sink = sink + auth.tagged(channel, payload.data(), payload.size()).size();
  });
  j["verify_us"] = usPerCall(n, [&](int) {
    sink = sink + auth.verify(channel, tagged.data(), tagged.size()).value_or(0);
  });
  return j;
}

nlohmann::json runAuth(const BenchOptions& opt) {
  std::vector<uint8_t> key(32);
  for (size_t i = 0; i < key.size(); ++i) key[i] = static_cast<uint8_t>(opt.seed + 31 * i);
  const common::MessageAuthenticator auth(key);
  const int n = opt.quick ? 2000 : 100000;
  tether::velocity_cmd_t cmd{};
  cmd.v = 0.3;
  std::vector<uint8_t> cmd_bytes(static_cast<size_t>(cmd.getEncodedSize()));
  cmd.encode(cmd_bytes.data(), 0, static_cast<int>(cmd_bytes.size()));

  nlohmann::json out;
  out["messages"] = n;
  out["tag_bytes"] = common::MessageAuthenticator::kTagBytes;
  out["velocity_cmd"] = costFor(auth, cmd_bytes, n);
  out["payload_1kB"] = costFor(auth, std::vector<uint8_t>(1024, 7), n);
  out["payload_51kB"] = costFor(auth, std::vector<uint8_t>(51 * 1024, 7), std::max(50, n / 50));
  std::cerr << "auth: velocity command tag " << out["velocity_cmd"]["tag_us"].get<double>()
            << " us, verify " << out["velocity_cmd"]["verify_us"].get<double>() << " us\n";
  return out;
}

const bool registered = registerSuite(
    "auth", "HMAC-SHA256 of the command channels: us per message to tag and to verify", runAuth);

}  // namespace
}  // namespace tether::bench
