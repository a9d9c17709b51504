#pragma once
// Running tether-session as a test does: a child process with its output in a log file, waited
// for with a timeout, and what it leaves in the session directory (summary.json, the list of
// the processes it started).

#include <sys/types.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace tether::testing {

// The programs of this build.
std::string binDir();
// A path in the temporary folder, removed if it exists.
std::string freshDir(const std::string& name);
// Starts tether-session with `args`; its stdout and stderr go to `log`.
pid_t startSessionProgram(const std::vector<std::string>& args, const std::string& log);
// Its exit code (128 + signal when killed); -1 after killing it when timeout_s passes.
int waitExit(pid_t pid, double timeout_s);
// Runs tether-session to its end (see startSessionProgram, waitExit).
int runSessionProgram(const std::vector<std::string>& args, const std::string& log,
                      double timeout_s);
nlohmann::json readSummary(const std::string& session_dir);
// The processes the session started (OUT/logs/children.txt).
std::vector<pid_t> childPids(const std::string& session_dir);
bool alive(pid_t pid);
std::string readText(const std::string& path);

}  // namespace tether::testing
