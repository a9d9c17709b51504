#include "common/lcm_node.h"

#include <cstdlib>

namespace tether::common {

std::string resolveLcmUrl(const std::string& cli_url) {
  std::string url = cli_url;
  if (url.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    url = (env && *env) ? env : kDefaultLcmUrl;
  }
  if (url.rfind("udpm://", 0) == 0 && url.find("recv_buf_size") == std::string::npos) {
    url += (url.find('?') == std::string::npos ? "?" : "&");
    url += "recv_buf_size=" + std::to_string(kRecvBufBytes);
  }
  return url;
}

std::string resolveAuthKeyFile(const std::string& cli_file) {
  if (!cli_file.empty()) return cli_file;
  const char* env = std::getenv("TETHER_AUTH_KEY");
  return env ? env : "";
}

LcmNode::LcmNode(const std::string& url, std::string prefix, const std::string& auth_key_file)
    : url_(resolveLcmUrl(url)), prefix_(std::move(prefix)), lcm_(url_) {
  if (!lcm_.good()) throw std::runtime_error("cannot open LCM at '" + url_ + "'");
  const std::string key = resolveAuthKeyFile(auth_key_file);
  if (!key.empty()) {
    auth_ = std::make_shared<const MessageAuthenticator>(MessageAuthenticator::fromKeyFile(key));
  }
}

bool LcmNode::handle(int timeout_ms) { return lcm_.handleTimeout(timeout_ms) >= 0; }

int LcmNode::handleAll(int timeout_ms, int max_messages) {
  int r = lcm_.handleTimeout(timeout_ms);
  if (r <= 0) return r;
  int n = 1;
  while (n < max_messages && (r = lcm_.handleTimeout(0)) > 0) ++n;
  return r < 0 ? -1 : n;
}

int64_t LcmNode::badMessageCount() const {
  int64_t n = 0;
  for (const auto& kv : decode_errors_) n += kv.second;
  for (const auto& kv : invalid_) n += kv.second;
  for (const auto& kv : unauthenticated_) n += kv.second;
  return n;
}

}  // namespace tether::common
