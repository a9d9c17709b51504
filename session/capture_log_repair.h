#pragma once
// A complete record of a mapping session: every capture the explorer's capture index holds must
// be a CAPTURE event of the session's LCM log, so that a learner or a replay reading the log
// sees every image. lcm-logger on a loaded host can drop a large datagram; the capture store
// (written atomically by the explorer) cannot, so what the log misses is rebuilt from the store
// and appended to the log. Appended events carry the log's last time stamp (the log stays in
// time order for lcm-logplayer); their image is the stored PNG, their camera intrinsics those
// of a logged capture, their tracker covariance zero (the index does not keep it).

#include <cstdint>
#include <string>
#include <vector>

namespace tether::session {

struct CaptureLogCheck {
  int captures = 0;                  // in the capture index
  int in_log = 0;                    // of them, with a CAPTURE event in the log
  int missing = 0;                   // captures - in_log
  int duplicate_events = 0;          // CAPTURE events repeating a capture id of the log
  std::vector<int64_t> missing_ids;  // capture ids, ascending
};

// Compares DIR's capture index with the log's CAPTURE events (channel prefix + CAPTURE). Throws
// std::runtime_error naming the file when the log or the index cannot be read.
CaptureLogCheck checkCaptureLog(const std::string& log_path, const std::string& session_dir,
                                const std::string& prefix = "");

// Appends a CAPTURE event for every capture of the index the log misses (all of its parts read,
// the last part appended to); returns the check from before the repair. Throws std::runtime_error
// naming the file (log not writable, image missing or unreadable).
CaptureLogCheck completeCaptureLog(const std::string& log_path, const std::string& session_dir,
                                   const std::string& prefix = "");

}  // namespace tether::session
