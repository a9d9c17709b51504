#pragma once
// `tether-log cut` and `filter`: a new log of some of another's events, in their order, with
// their time stamps. The input is read through common::LcmLogReader, so a damaged input yields
// the events around the damage.

#include <cstdint>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <string>

#include "logtool/log_progress.h"

namespace tether::logtool {

struct CopyResult {
  int64_t read = 0, written = 0;
  int64_t damaged_regions = 0;  // of the input, stepped over
};

using EventFilter = std::function<bool(const lcm::LogEvent&)>;

// Writes to `out` the events of `in` that `keep` accepts. Throws std::runtime_error naming the
// file when `in` cannot be read, `out` cannot be written, or both are the same file.
CopyResult copyLog(const std::string& in, const std::string& out, const EventFilter& keep,
                   const ProgressFn& progress = {});

// The events from `from_s` (included) to `to_s` (excluded), seconds after the first event's time
// stamp. Throws std::invalid_argument unless 0 <= from_s < to_s.
CopyResult cutLog(const std::string& in, const std::string& out, double from_s, double to_s,
                  const ProgressFn& progress = {});

// The events whose whole channel name matches the ECMAScript regular expression (as lcm-logplayer
// and LCM subscriptions match). Throws std::invalid_argument for an expression that is none.
CopyResult filterLog(const std::string& in, const std::string& out, const std::string& regex,
                     const ProgressFn& progress = {});

}  // namespace tether::logtool
