#pragma once
// Reads an LCM log file event by event with lcm::LogFile, and steps over damage: where
// LogFile stops before the end of the file (bytes that are no event, a torn event), it
// searches for the next event header and carries on. Each damaged stretch is reported once.
// Every tether tool that reads logs (learner, base re-run, viewer, launcher reports) reads them
// through this, so a damaged log reads the same everywhere.

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>

#include "common/lcm_decode.h"
#include "common/message_auth.h"

namespace tether::common {

class LcmLogReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  explicit LcmLogReader(const std::string& path);

  // The next event, or null at the end. Valid until the next call.
  const lcm::LogEvent* next();

  // Bytes read so far and the file's size (progress of a long read).
  long position() const;
  long size() const { return size_; }

  // Damaged stretches skipped so far, and a description of the last one.
  int64_t damagedRegions() const { return damaged_; }
  const std::string& lastDamage() const { return last_damage_; }

 private:
  // Seeks to the first event header at or after `from`; false when there is none.
  bool resync(long from);

  std::string path_;
  std::unique_ptr<lcm::LogFile> log_;
  long size_ = 0;
  int64_t damaged_ = 0;
  std::string last_damage_;
};

// Decodes an event's payload as Msg (common/lcm_decode.h: false, never a throw, when it does not
// decode whole). A command recorded from an authenticated session ends in its tag
// (message_auth.h): the message before it is read, unchecked; a log is a record, not the bus.
template <typename Msg>
bool decodeEvent(const lcm::LogEvent& ev, Msg& msg) {
  if (ev.datalen < 0) return false;
  const auto size = static_cast<size_t>(ev.datalen);
  if (decodeMessage(ev.data, size, msg)) return true;
  constexpr size_t kTag = MessageAuthenticator::kTagBytes;
  return MessageAuthenticator::covers(ev.channel) && size > kTag &&
         decodeMessage(ev.data, size - kTag, msg);
}

}  // namespace tether::common
