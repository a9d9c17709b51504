#include "tests/session/session_runs.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace tether::testing {

std::string binDir() { return std::string(TETHER_BINARY_DIR) + "/bin"; }

std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d.string();
}

pid_t startSessionProgram(const std::vector<std::string>& args, const std::string& log) {
  const std::string exe = binDir() + "/tether-session";
  std::vector<std::string> all = {exe};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stderr) || !freopen(log.c_str(), "a", stdout)) _exit(126);
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

int runSessionProgram(const std::vector<std::string>& args, const std::string& log,
                      double timeout_s) {
  return waitExit(startSessionProgram(args, log), timeout_s);
}

nlohmann::json readSummary(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

std::vector<pid_t> childPids(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "logs" / "children.txt");
  std::vector<pid_t> out;
  std::string name;
  pid_t pid;
  while (in >> name >> pid) out.push_back(pid);
  return out;
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace tether::testing
