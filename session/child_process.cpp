#include "session/child_process.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace tether::session {

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, std::string log_path)
    : name_(std::move(name)), argv_(std::move(argv)), log_path_(std::move(log_path)) {
  const int fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("cannot open log file " + log_path_);
  const pid_t launcher = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(fd);
    throw std::runtime_error("cannot fork for " + name_);
  }
  if (pid_ == 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
    // Its own process group: a terminal's Ctrl-C reaches the launcher only, which then ends
    // the children in order (the logger last, so that it records everything).
    ::setpgid(0, 0);
    // A launcher killed outright (kill -9) takes its children with it, so that a resumed
    // session never meets the processes of the run before.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != launcher) ::_exit(1);
    std::vector<char*> args;
    for (auto& a : argv_) args.push_back(a.data());
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "cannot start %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fd);
}

ChildProcess::~ChildProcess() {
  if (!poll()) stop(2.0);
}

std::string ChildProcess::commandLine() const {
  std::string s;
  for (const auto& a : argv_) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::optional<std::string> ChildProcess::poll() {
  if (ended_) return ended_;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == 0) return std::nullopt;
  if (r < 0) {
    ended_ = "lost (waitpid failed)";
  } else if (WIFEXITED(status)) {
    ended_ = "exit " + std::to_string(WEXITSTATUS(status));
  } else if (WIFSIGNALED(status)) {
    ended_ = "signal " + std::to_string(WTERMSIG(status));
  } else {
    return std::nullopt;
  }
  return ended_;
}

std::string ChildProcess::stop(double grace_s) {
  for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
    if (poll()) return *ended_;
    ::kill(pid_, sig);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s);
    while (std::chrono::steady_clock::now() < until) {
      if (poll()) return *ended_;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return poll().value_or("still running");
}

std::string ChildProcess::logTail(int lines) const {
  std::ifstream in(log_path_);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (static_cast<int>(tail.size()) > lines) tail.pop_front();
  }
  std::ostringstream os;
  for (const auto& l : tail) os << "    " << l << "\n";
  return os.str();
}

int pickFreeUdpPort() {
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) throw std::runtime_error("cannot open a UDP socket to pick a port");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = 0;
  socklen_t len = sizeof addr;
  if (::bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    ::close(s);
    throw std::runtime_error("cannot bind a UDP socket to pick a port");
  }
  ::close(s);
  return ntohs(addr.sin_port);
}

}  // namespace tether::session
