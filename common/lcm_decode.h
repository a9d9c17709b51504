#pragma once
// The first step of every process's input path, shared by LcmNode's subscriptions, log readers
// and the fuzz harnesses: one LCM message of type Msg from the bytes received. Needs only the
// generated types, no LCM instance.

#include <climits>
#include <cstddef>
#include <exception>

namespace tether::common {

// True only when the whole buffer is one message of type Msg (its fingerprint and every field).
// A forged body is a message that does not decode, never an exception out of here.
template <typename Msg>
bool decodeMessage(const void* data, size_t size, Msg& msg) {
  if (size > static_cast<size_t>(INT_MAX)) return false;
  const int n = static_cast<int>(size);
  try {
    return msg.decode(data, 0, n) == n;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace tether::common
