#pragma once
// What a hostile host on the LAN publishes (tether-flood): on tether's own channels, messages
// that no subscriber may act on. Made from a seed, as plain bytes (no LCM):
// - random: random bytes, or the channel type's fingerprint followed by a random body;
// - foreign: a well-formed message of another type (its own valid fingerprint);
// - absurd: a well-formed message of the channel's own type with one absurd value: a time of
//   -1, -2^40 or 2^62, a number NaN, ±inf or ±1e308, a 10 MB string (rare), or an array count
//   patched in the encoded bytes to a negative or huge value.
// Each message says what a subscriber must find when it checks it (relay/channel_types.h):
// undecodable, or decodable and invalid.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "relay/channel_types.h"

namespace tether::relay {

enum class HostileKind { kRandom, kForeign, kAbsurd };
const char* hostileKindName(HostileKind k);
// "random,foreign,absurd" (any non-empty subset); throws std::invalid_argument naming the word.
std::vector<HostileKind> parseHostileKinds(const std::string& text);

struct HostileMessage {
  std::string channel;  // without a prefix
  HostileKind kind = HostileKind::kRandom;
  std::string what;  // the variant: "random_bytes", "type:odometry_t", "nan", ...
  Reception expected = Reception::kUndecodable;  // kUndecodable or kInvalid, never kAccepted
  std::vector<uint8_t> bytes;
};

struct HostileParams {
  uint64_t seed = 1;
  std::vector<std::string> channels = tetherChannels();  // without a prefix
  std::vector<HostileKind> kinds{HostileKind::kRandom, HostileKind::kForeign, HostileKind::kAbsurd};
  // Share of absurd messages that carry a 10 MB string (where the type has a string): at
  // 2 kHz on every channel about one a second, so that a short session meets a few and they
  // do not fill every receive buffer.
  double huge_string_share = 1.0 / 200.0;
};

// The tether channels whose whole name matches the ECMAScript regex; throws
// std::invalid_argument when the regex does not compile or matches none.
std::vector<std::string> channelsMatching(const std::string& regex);

class HostileTraffic {
 public:
  // Throws std::invalid_argument for no channel, no kind, a channel that is not tether's or a
  // share outside [0, 1].
  explicit HostileTraffic(HostileParams p);
  // The next message: a channel, then a kind, drawn uniformly.
  HostileMessage next();
  // One of the given kind on the given channel.
  HostileMessage make(const std::string& channel, HostileKind kind);
  // A well-formed message of the channel's type with plausible values (what an absurd one is
  // made from: it differs from this only in the value its `what` names).
  std::vector<uint8_t> plausible(const std::string& channel);

 private:
  HostileMessage random(const std::string& channel);
  HostileMessage foreign(const std::string& channel);
  HostileMessage absurd(const std::string& channel);

  HostileParams p_;
  std::mt19937_64 rng_;
};

}  // namespace tether::relay
