#pragma once
// Optional authentication of the command channels. LCM has no authentication: anyone on the
// network can publish EXPLORER_CMD. With a shared key, a process appends to every message it
// publishes on a command channel an HMAC-SHA256 tag over the channel's name and the message,
// and a receiving process with the key drops (and counts) every message on those channels
// whose tag is missing or wrong. Processes without the key see tagged messages as undecodable:
// either every process of a session has the key or none.
//
// The tag proves who wrote a message, not when: a recorded command replayed later carries a
// valid tag (the receivers' own checks of message time are the only defence against that).
//
// Key file: the key as hexadecimal text, at least 32 digits (16 bytes), e.g. from
// `openssl rand -hex 32 > tether.key && chmod 600 tether.key`; a file others may read is refused.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::common {

class AuthKeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class MessageAuthenticator {
 public:
  static constexpr size_t kTagBytes = 32;  // HMAC-SHA256
  static constexpr size_t kMinKeyBytes = 16;

  // Throws AuthKeyError if the key is shorter than kMinKeyBytes.
  explicit MessageAuthenticator(std::vector<uint8_t> key);
  // Throws AuthKeyError naming the file: missing, readable by others, not hexadecimal, too short.
  static MessageAuthenticator fromKeyFile(const std::string& file);

  // The channels whose messages carry a tag: names (with or without a prefix) ending in _CMD,
  // CAMERA_REQUEST or RELOCATION (the relocation handshake).
  static bool covers(const std::string& channel);

  // The message followed by its tag for `channel` (the full channel name, prefix included).
  std::vector<uint8_t> tagged(const std::string& channel, const void* data, size_t size) const;
  // The length of the message without its tag if the tag is right for `channel`, else none.
  std::optional<size_t> verify(const std::string& channel, const void* data, size_t size) const;

 private:
  std::vector<uint8_t> tag(const std::string& channel, const void* data, size_t size) const;
  std::vector<uint8_t> key_;
};

}  // namespace tether::common
