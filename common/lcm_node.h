#pragma once
// A process's connection to the LCM bus: URL and channel-prefix handling, subscriptions that
// take a std::function (LCM 1.3.1 only offers member-function and plain-function subscribe),
// per-channel counts of messages that failed to decode or validate, and the optional
// authentication of the command channels (message_auth.h). A bad message is counted and
// skipped, never fatal.

#include <cstdint>
#include <exception>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/lcm_decode.h"
#include "common/message_auth.h"

namespace tether::common {

// The LCM URL used when neither --lcm-url nor LCM_DEFAULT_URL is given.
constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";
// Receive buffer large enough for a burst of compressed images.
constexpr int kRecvBufBytes = 8 * 1024 * 1024;

// cli_url if non-empty, else $LCM_DEFAULT_URL, else kDefaultLcmUrl; udpm URLs get a large
// recv_buf_size unless they already set one.
std::string resolveLcmUrl(const std::string& cli_url);

// cli_file if non-empty, else $TETHER_AUTH_KEY; empty: no authentication.
std::string resolveAuthKeyFile(const std::string& cli_file);

// A message handler. `recv_utime` is the wall-clock receive time; use message utime for logic.
template <typename Msg>
using Handler = std::function<void(const Msg& msg, const std::string& channel)>;

class LcmNode {
 public:
  // Throws std::runtime_error naming the URL if LCM cannot start. With a key file (or
  // $TETHER_AUTH_KEY, resolveAuthKeyFile) the command channels are authenticated
  // (authenticate()); a bad key file throws AuthKeyError naming it.
  LcmNode(const std::string& url, std::string prefix, const std::string& auth_key_file = "");
  LcmNode(const LcmNode&) = delete;
  LcmNode& operator=(const LcmNode&) = delete;

  const std::string& url() const { return url_; }
  const std::string& prefix() const { return prefix_; }
  std::string channel(const std::string& name) const { return prefix_ + name; }
  lcm::LCM& lcm() { return lcm_; }

  // From now on, messages on the channels MessageAuthenticator::covers are published with a
  // tag, and received ones without a valid tag are dropped and counted (unauthenticated()).
  void authenticate(std::shared_ptr<const MessageAuthenticator> auth) { auth_ = std::move(auth); }
  bool authenticated() const { return auth_ != nullptr; }

  // Subscribes to prefix + name. `validate` may return an error text to reject the message.
  template <typename Msg>
  void subscribe(const std::string& name, Handler<Msg> handler,
                 std::function<std::optional<std::string>(const Msg&)> validate = {});

  template <typename Msg>
  void publish(const std::string& name, const Msg& msg) {
    if (!auth_ || !MessageAuthenticator::covers(name)) {
      lcm_.publish(channel(name), &msg);
      return;
    }
    std::vector<uint8_t> bytes(static_cast<size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    const std::string ch = channel(name);
    const std::vector<uint8_t> tagged = auth_->tagged(ch, bytes.data(), bytes.size());
    lcm_.publish(ch, tagged.data(), static_cast<unsigned int>(tagged.size()));
  }

  // Handles messages for at most timeout_ms; returns false on an LCM error.
  bool handle(int timeout_ms);
  // Waits up to timeout_ms for a message, then handles every message already waiting; returns
  // how many were handled (-1 on an LCM error). Lets a process act once on the newest state.
  int handleAll(int timeout_ms, int max_messages = 10000);

  // Per channel: messages that could not be decoded, that failed validation, and (with
  // authenticate()) that carried no valid tag.
  const std::map<std::string, int64_t>& decodeErrors() const { return decode_errors_; }
  const std::map<std::string, int64_t>& invalidMessages() const { return invalid_; }
  const std::map<std::string, int64_t>& unauthenticated() const { return unauthenticated_; }
  int64_t badMessageCount() const;
  const std::string& lastError() const { return last_error_; }

 private:
  struct RawHandler {
    std::function<void(const lcm::ReceiveBuffer*, const std::string&)> fn;
    void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
      fn(rbuf, channel);
    }
  };

  std::string url_;
  std::string prefix_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<RawHandler>> handlers_;
  std::map<std::string, int64_t> decode_errors_;
  std::map<std::string, int64_t> invalid_;
  std::map<std::string, int64_t> unauthenticated_;
  std::shared_ptr<const MessageAuthenticator> auth_;
  std::string last_error_;
};

template <typename Msg>
void LcmNode::subscribe(const std::string& name, Handler<Msg> handler,
                        std::function<std::optional<std::string>(const Msg&)> validate) {
  auto raw = std::make_unique<RawHandler>();
  const bool covered = MessageAuthenticator::covers(name);
  raw->fn = [this, covered, handler = std::move(handler), validate = std::move(validate)](
                const lcm::ReceiveBuffer* rbuf, const std::string& ch) {
    size_t size = rbuf->data_size;
    if (auth_ && covered) {
      const std::optional<size_t> n = auth_->verify(ch, rbuf->data, size);
      if (!n) {
        ++unauthenticated_[ch];
        last_error_ = ch + ": message without a valid authentication tag";
        return;
      }
      size = *n;
    }
    Msg msg;
    if (!decodeMessage(rbuf->data, size, msg)) {
      ++decode_errors_[ch];
      last_error_ = ch + ": message could not be decoded";
      return;
    }
    if (validate) {
      if (auto err = validate(msg)) {
        ++invalid_[ch];
        last_error_ = ch + ": " + *err;
        return;
      }
    }
    // A process never dies on one bad message: what its handler refuses is counted.
    try {
      handler(msg, ch);
    } catch (const std::exception& e) {
      ++invalid_[ch];
      last_error_ = ch + ": " + e.what();
    }
  };
  lcm_.subscribe(channel(name), &RawHandler::onMessage, raw.get());
  handlers_.push_back(std::move(raw));
}

}  // namespace tether::common
