// The hostile messages of tether-flood: each kind is what it claims to be for a subscriber that
// decodes and validates (relay/channel_types.h), on every channel.
#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "relay/hostile_traffic.h"

using tether::relay::HostileKind;
using tether::relay::HostileMessage;
using tether::relay::HostileParams;
using tether::relay::HostileTraffic;
using tether::relay::receiveOn;
using tether::relay::Reception;
using tether::relay::tetherChannels;

namespace {
Reception received(const HostileMessage& m, std::string* error = nullptr) {
  return receiveOn(m.channel, m.bytes.data(), m.bytes.size(), error);
}
}  // namespace

TEST_CASE("the plausible message of every channel is accepted", "[relay][flood]") {
  HostileTraffic t(HostileParams{});
  for (const auto& ch : tetherChannels()) {
    const auto b = t.plausible(ch);
    std::string error;
    INFO(ch << ": " << error);
    CHECK(receiveOn(ch, b.data(), b.size(), &error) == Reception::kAccepted);
  }
}

TEST_CASE("random bytes and another type's messages do not decode on any channel",
          "[relay][flood]") {
  HostileTraffic t(HostileParams{});
  std::set<std::string> variants;
  for (const auto& ch : tetherChannels()) {
    for (int i = 0; i < 200; ++i) {
      for (HostileKind k : {HostileKind::kRandom, HostileKind::kForeign}) {
        const HostileMessage m = t.make(ch, k);
        INFO(ch << " " << m.what);
        REQUIRE(m.expected == Reception::kUndecodable);
        CHECK(received(m) == Reception::kUndecodable);
        variants.insert(m.what.substr(0, m.what.find(':')));
      }
    }
  }
  CHECK(variants == std::set<std::string>{"random_bytes", "fingerprint_random_body", "type"});
}

TEST_CASE("a foreign message is a whole message of another type, with its own fingerprint",
          "[relay][flood]") {
  HostileTraffic t(HostileParams{});
  for (int i = 0; i < 50; ++i) {
    const HostileMessage m = t.make("EXPLORER_ODOM", HostileKind::kForeign);
    REQUIRE(m.what.rfind("type:", 0) == 0);
    CHECK(m.what != "type:odometry_t");
    // It is accepted on a channel of its own type.
    bool accepted_somewhere = false;
    for (const auto& ch : tetherChannels()) {
      if ("type:" + tether::relay::messageTypeOf(ch) == m.what)
        accepted_somewhere = receiveOn(ch, m.bytes.data(), m.bytes.size()) == Reception::kAccepted;
    }
    CHECK(accepted_somewhere);
  }
}

TEST_CASE(
    "an absurd message decodes but fails validation on every channel (or its patched "
    "count does not decode)",
    "[relay][flood]") {
  HostileParams p;
  p.huge_string_share = 0.05;  // enough of them to see each string field refused
  HostileTraffic t(p);
  std::map<std::string, int> by_what;
  for (const auto& ch : tetherChannels()) {
    std::set<std::string> seen;
    for (int i = 0; i < 400; ++i) {
      const HostileMessage m = t.make(ch, HostileKind::kAbsurd);
      std::string error;
      const Reception r = received(m, &error);
      INFO(ch << " " << m.what << " -> " << tether::relay::receptionName(r) << " " << error);
      CHECK(r == m.expected);
      if (m.what.rfind("count_", 0) == 0) {
        CHECK(m.expected == Reception::kUndecodable);
      } else {
        CHECK(m.expected == Reception::kInvalid);
      }
      seen.insert(m.what);
      ++by_what[m.what];
    }
    INFO(ch);
    CHECK(seen.count("time_future"));
    CHECK(seen.count("time_zero"));
  }
  for (const char* w : {"nan", "inf", "-inf", "1e308", "-1e308", "time_negative", "count_negative",
                        "count_huge", "string_10mb"}) {
    INFO(w);
    CHECK(by_what[w] > 0);
  }
}

TEST_CASE("the same seed makes the same traffic, and channels and kinds are chosen as asked",
          "[relay][flood]") {
  HostileParams p;
  p.seed = 7;
  p.channels = tether::relay::channelsMatching(".*_CMD");
  p.kinds = tether::relay::parseHostileKinds("absurd,random");
  HostileTraffic a(p), b(p);
  std::set<std::string> channels;
  for (int i = 0; i < 300; ++i) {
    const HostileMessage x = a.next(), y = b.next();
    CHECK(x.bytes == y.bytes);
    CHECK(x.kind != HostileKind::kForeign);
    channels.insert(x.channel);
  }
  CHECK(channels == std::set<std::string>{"BASE_CMD", "EXPLORER_CMD"});
  CHECK_THROWS_WITH(tether::relay::parseHostileKinds("absurd,loud"), Catch::Contains("loud"));
  CHECK_THROWS_AS(tether::relay::channelsMatching("NOPE"), std::invalid_argument);
  CHECK_THROWS_AS(tether::relay::channelsMatching("("), std::invalid_argument);
}
