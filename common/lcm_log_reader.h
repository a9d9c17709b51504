#pragma once
// Reads an LCM log file event by event with lcm::LogFile, and steps over damage: where
// LogFile stops before the end of the file (bytes that are no event, a torn event), it
// searches for the next event header and carries on. Each damaged stretch is reported once.
// Every tether tool that reads logs (learner, base re-run, viewer, launcher reports) reads them
// through this, so a damaged log reads the same everywhere. A session that was resumed recorded
// each run into a part of its own (NAME.lcmlog, NAME.1.lcmlog, NAME.2.lcmlog, ...): opened at
// the first part, the reader reads them all, in order, as one log.

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "common/lcm_decode.h"
#include "common/message_auth.h"

namespace tether::common {

// The parts of the log recorded at `path`: `path` itself, then each next part (nextLogPart)
// that exists beside it, in order. From a later part's path (NAME.1.lcmlog) on: that part and those
// after it.
std::vector<std::string> logParts(const std::string& path);
// The file the part after `part` is recorded into: NAME.lcmlog -> NAME.1.lcmlog,
// NAME.1.lcmlog -> NAME.2.lcmlog (a name without .lcmlog gets .1, .2, ...).
std::string nextLogPart(const std::string& part);

class LcmLogReader {
 public:
  // Reads every part of the log at `path` (logParts). Throws std::runtime_error naming the
  // file when one cannot be opened.
  explicit LcmLogReader(const std::string& path);

  // The next event, or null at the end. Valid until the next call.
  const lcm::LogEvent* next();

  // Bytes read so far and the size of all parts (progress of a long read).
  long position() const;
  long size() const { return size_; }
  const std::vector<std::string>& parts() const { return parts_; }

  // Damaged stretches skipped so far, and a description of the last one.
  int64_t damagedRegions() const { return damaged_; }
  const std::string& lastDamage() const { return last_damage_; }

 private:
  // Opens part `index`; throws as the constructor does.
  void open(size_t index);
  // Seeks to the first event header at or after `from` in the open part; false when there is
  // none.
  bool resync(long from);

  std::vector<std::string> parts_;
  size_t part_ = 0;
  std::unique_ptr<lcm::LogFile> log_;
  long part_size_ = 0, before_part_ = 0;  // the open part's size; bytes of the parts before it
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
