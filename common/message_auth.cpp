#include "common/message_auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>

#include <cctype>
#include <fstream>
#include <sstream>

namespace tether::common {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw AuthKeyError("key file '" + file + "': " + what);
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

MessageAuthenticator::MessageAuthenticator(std::vector<uint8_t> key) : key_(std::move(key)) {
  if (key_.size() < kMinKeyBytes) {
    throw AuthKeyError("an authentication key needs at least " + std::to_string(kMinKeyBytes) +
                       " bytes, got " + std::to_string(key_.size()));
  }
}

MessageAuthenticator MessageAuthenticator::fromKeyFile(const std::string& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) fail(file, "does not exist");
  if (st.st_mode & (S_IRGRP | S_IROTH)) fail(file, "may be read by others (chmod 600 it)");
  std::ifstream in(file);
  if (!in) fail(file, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<uint8_t> key;
  int high = -1;
  for (char c : text.str()) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    const int v = hexValue(c);
    if (v < 0) fail(file, std::string("must hold the key in hexadecimal, found '") + c + "'");
    if (high < 0) {
      high = v;
    } else {
      key.push_back(static_cast<uint8_t>(high * 16 + v));
      high = -1;
    }
  }
  if (high >= 0) fail(file, "holds an odd number of hexadecimal digits");
  if (key.size() < kMinKeyBytes) {
    fail(file, "holds " + std::to_string(2 * key.size()) + " hexadecimal digits, at least " +
                   std::to_string(2 * kMinKeyBytes) + " are needed");
  }
  return MessageAuthenticator(std::move(key));
}

bool MessageAuthenticator::covers(const std::string& channel) {
  for (const std::string end : {"_CMD", "CAMERA_REQUEST", "RELOCATION"}) {
    if (channel.size() >= end.size() &&
        channel.compare(channel.size() - end.size(), end.size(), end) == 0)
      return true;
  }
  return false;
}

std::vector<uint8_t> MessageAuthenticator::tag(const std::string& channel, const void* data,
                                               size_t size) const {
  // The channel's name and a separator first, so that a tagged message cannot be moved to
  // another command channel.
  std::vector<uint8_t> text(channel.begin(), channel.end());
  text.push_back(0);
  const auto* bytes = static_cast<const uint8_t*>(data);
  text.insert(text.end(), bytes, bytes + size);
  std::vector<uint8_t> out(EVP_MAX_MD_SIZE);
  unsigned int n = 0;
  HMAC(EVP_sha256(), key_.data(), static_cast<int>(key_.size()), text.data(), text.size(),
       out.data(), &n);
  out.resize(n);
  return out;
}

std::vector<uint8_t> MessageAuthenticator::tagged(const std::string& channel, const void* data,
                                                  size_t size) const {
  const auto* bytes = static_cast<const uint8_t*>(data);
  std::vector<uint8_t> out(bytes, bytes + size);
  const std::vector<uint8_t> t = tag(channel, data, size);
  out.insert(out.end(), t.begin(), t.end());
  return out;
}

std::optional<size_t> MessageAuthenticator::verify(const std::string& channel, const void* data,
                                                   size_t size) const {
  if (size < kTagBytes) return std::nullopt;
  const size_t n = size - kTagBytes;
  const std::vector<uint8_t> want = tag(channel, data, n);
  // Constant time: how much of a forged tag matched must not show in the time taken.
  if (CRYPTO_memcmp(want.data(), static_cast<const uint8_t*>(data) + n, kTagBytes) != 0)
    return std::nullopt;
  return n;
}

}  // namespace tether::common
