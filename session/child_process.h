#pragma once
// A child process of the session launcher: started with its output going to a log file,
// watched for an unexpected exit, and ended politely (SIGINT, then SIGTERM, then SIGKILL).

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace tether::session {

class ChildProcess {
 public:
  // Starts `argv[0]` (searched on PATH if it has no slash) with stdout and stderr appended to
  // log_path. Throws std::runtime_error if it cannot be started.
  ChildProcess(std::string name, std::vector<std::string> argv, std::string log_path);
  ~ChildProcess();  // ends the child if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::string& logPath() const { return log_path_; }
  std::string commandLine() const;

  // Non-blocking: the exit status text if it has ended ("exit 3", "signal 11"), else nothing.
  std::optional<std::string> poll();
  bool running() { return !poll().has_value(); }
  // SIGINT, wait up to grace_s, then SIGTERM, then SIGKILL. Returns how it ended.
  std::string stop(double grace_s = 5.0);
  // The last `lines` lines of its log.
  std::string logTail(int lines = 20) const;

 private:
  std::string name_;
  std::vector<std::string> argv_;
  std::string log_path_;
  pid_t pid_ = -1;
  std::optional<std::string> ended_;
};

// A UDP port that was free on this host a moment ago (bound and released), for an LCM URL
// of this session alone.
int pickFreeUdpPort();

}  // namespace tether::session
