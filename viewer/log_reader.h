#pragma once
// Reads an LCM log file event by event with lcm::LogFile, and steps over damage: where
// LogFile stops before the end of the file (bytes that are no event, a torn event), it
// searches for the next event header and carries on. Each damaged stretch is reported once.
// Part of the tether-view program (it touches LCM), not of the drawing library.

#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>

namespace tether::viewer {

class LogReader {
 public:
  // Throws std::runtime_error naming the file when it cannot be opened.
  explicit LogReader(const std::string& path);

  // The next event, or null at the end. Valid until the next call.
  const lcm::LogEvent* next();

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

}  // namespace tether::viewer
