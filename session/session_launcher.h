#pragma once
// What every tether-session mode does with its processes: starts them on the session's LCM URL
// with their logs in OUT/logs, follows the explorer's STATUS for a progress line with an ETA,
// and ends the session when the explorer reports "done", on Ctrl-C, at a simulation-time limit,
// when a child dies or when the explorer makes no progress. Then it stops the children in the
// reverse order of their start, the logger (started first) last so that it records their final
// words. The mode decides which processes to start and what the progress line counts.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/lcm_node.h"
#include "session/child_process.h"

namespace tether::session {

struct LaunchOptions {
  std::string out_dir;             // the session directory; children's logs in OUT/logs
  std::string url;                 // the session's LCM URL
  double stall_s = 60.0;           // wall s without explorer progress before giving up
  double max_sim_s = 0.0;          // end after this much simulation time (0: no limit)
  std::string unit = "waypoints";  // what the explorer's done/total count, for the progress line
  // Explorer STATUS counters shown on the progress line (label, counter name); a change of one
  // counts as progress, as a change of done does.
  std::vector<std::pair<std::string, std::string>> shown_counters;
  std::string peer = "";  // another process whose state the progress line shows ("base")
  std::string done_reason = "plan done";  // the stop reason when the explorer is done
  // The file the first child (the logger) records into: it is stopped once the file has not
  // grown for half a second (at most 5 s), so that it writes what it has received. Empty: a
  // fixed pause of half a second.
  std::string recorded_log;
};

struct LaunchOutcome {
  std::string stop_reason;  // done_reason, "interrupted", "simulation time limit", ...
  int rc = 0;               // 0, 1 (a child died, stalled) or 130 (interrupted)
};

// The explorer's last STATUS as the launcher received it, live (the recorded log may miss it:
// a logger on a loaded host can drop a datagram).
struct ExplorerProgress {
  int done = 0, total = 0;
  std::string state;
};

class SessionLauncher {
 public:
  // Subscribes STATUS on the URL; installs the SIGINT / SIGTERM handlers.
  explicit SessionLauncher(LaunchOptions options);
  ~SessionLauncher();  // stops what is still running
  SessionLauncher(const SessionLauncher&) = delete;
  SessionLauncher& operator=(const SessionLauncher&) = delete;

  // Starts a child (its log in OUT/logs/NAME.log). Throws std::runtime_error if it cannot.
  ChildProcess& start(const std::string& name, std::vector<std::string> argv);
  // Waits until `child`'s log holds `text` (it is ready). Throws std::runtime_error naming the
  // child and the tail of its log if it ends or timeout_s passes first, or on Ctrl-C.
  void waitUntilLogged(const ChildProcess& child, const std::string& text, double timeout_s);
  // Writes OUT/logs/children.txt ("name pid" per line): which processes belong to the session.
  void writeChildList() const;
  // Follows the session until it ends (see above).
  LaunchOutcome run();
  // Stops every child, last started first. A clean end (`expect_clean`) reports a child that
  // does not end with exit 0.
  void stopAll(bool expect_clean);
  // nullopt until the explorer's first STATUS.
  std::optional<ExplorerProgress> explorerProgress() const;
  // What the launcher's own STATUS subscription rejected (common::rejectCounters).
  std::map<std::string, int64_t> rejects() const;

 private:
  void onStatus(const std::string& process, int done, int total, const std::string& state,
                const std::vector<int64_t>& shown, int64_t utime);
  void printProgress(double wall_s) const;

  LaunchOptions o_;
  common::LcmNode node_;
  std::vector<std::unique_ptr<ChildProcess>> children_;
  std::vector<std::uintmax_t> log_start_;  // size of each child's log before it started
  // Progress from STATUS.
  int done_ = 0, total_ = 0;
  std::vector<int64_t> shown_;
  std::string explorer_state_ = "starting", peer_state_ = "starting";
  int64_t sim_utime_ = 0, first_sim_utime_ = 0;
  bool finished_ = false, seen_ = false;
  std::chrono::steady_clock::time_point last_progress_;
};

// A session's LCM URL: the project's multicast group on a UDP port free on this host.
std::string freshSessionUrl();
// The folder of the running program (where its sibling programs are).
std::string programDir();

}  // namespace tether::session
