#include "session/session_launcher.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/channels.h"
#include "common/message_validation.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "explorer_robot/explorer_processes.h"
#include "tether/status_t.hpp"

namespace tether::session {

namespace fs = std::filesystem;

namespace {

bool stderrIsTerminal() {
  static const bool tty = ::isatty(::fileno(stderr)) != 0;
  return tty;
}

std::string formatDuration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  std::ostringstream os;
  const int m = static_cast<int>(s) / 60;
  if (m > 0) os << m << "m";
  os << static_cast<int>(s) % 60 << "s";
  return os.str();
}

int64_t counter(const tether::status_t& m, const std::string& name) {
  for (int i = 0; i < m.num_counters; ++i)
    if (m.counter_names[i] == name) return m.counter_values[i];
  return -1;
}

// Whether the file holds `text` after its first `from` bytes.
bool fileHolds(const std::string& path, const std::string& text, std::uintmax_t from) {
  std::ifstream in(path);
  in.seekg(static_cast<std::streamoff>(from));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find(text) != std::string::npos;
}

}  // namespace

SessionLauncher::SessionLauncher(LaunchOptions options)
    : o_(std::move(options)),
      node_(o_.url, ""),
      shown_(o_.shown_counters.size(), 0),
      last_progress_(std::chrono::steady_clock::now()) {
  common::installShutdownHandlers();
  node_.subscribe<tether::status_t>(
      common::channels::kStatus,
      [this](const tether::status_t& m, const std::string&) {
        std::vector<int64_t> shown;
        for (const auto& c : o_.shown_counters) shown.push_back(counter(m, c.second));
        onStatus(m.process, m.done, m.total, m.state, shown, m.utime);
      },
      common::validateMessage<tether::status_t>);
}

SessionLauncher::~SessionLauncher() { stopAll(false); }

void SessionLauncher::onStatus(const std::string& process, int done, int total,
                               const std::string& state, const std::vector<int64_t>& shown,
                               int64_t utime) {
  sim_utime_ = std::max(sim_utime_, utime);
  if (first_sim_utime_ == 0) first_sim_utime_ = utime;
  if (process == "explorer") {
    bool moved = done != done_;
    for (std::size_t i = 0; i < shown.size(); ++i) {
      const int64_t v = std::max<int64_t>(0, shown[i]);
      moved = moved || v > shown_[i];
      shown_[i] = std::max(shown_[i], v);
    }
    if (moved) last_progress_ = std::chrono::steady_clock::now();
    done_ = done;
    total_ = total;
    seen_ = true;
    explorer_state_ = state;
    if (state == "done") finished_ = true;
  } else if (!o_.peer.empty() && process == o_.peer) {
    peer_state_ = state;
  }
}

ChildProcess& SessionLauncher::start(const std::string& name, std::vector<std::string> argv) {
  const std::string log = (fs::path(o_.out_dir) / "logs" / (name + ".log")).string();
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(log, ec);
  log_start_.push_back(ec ? 0 : size);  // the log is appended to: a rerun's starts here
  children_.push_back(std::make_unique<ChildProcess>(name, std::move(argv), log));
  return *children_.back();
}

void SessionLauncher::waitUntilLogged(const ChildProcess& child, const std::string& text,
                                      double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (std::size_t i = 0; i < children_.size(); ++i) {
    ChildProcess* c = children_[i].get();
    if (c != &child) continue;
    while (!fileHolds(c->logPath(), text, log_start_[i])) {
      std::string why;
      if (auto how = c->poll())
        why = "ended (" + *how + ")";
      else if (common::shutdownRequested())
        why = "was interrupted";
      else if (std::chrono::steady_clock::now() > until)
        why = "was not ready after " + std::to_string(static_cast<int>(timeout_s)) + " s";
      if (!why.empty()) {
        throw std::runtime_error(c->name() + " " + why + " before it said '" + text +
                                 "'; last lines of " + c->logPath() + ":\n" + c->logTail());
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return;
  }
  throw std::invalid_argument("waitUntilLogged: not a child of this session");
}

void SessionLauncher::writeChildList() const {
  std::ofstream pids(fs::path(o_.out_dir) / "logs" / "children.txt");
  for (const auto& c : children_) pids << c->name() << " " << c->pid() << "\n";
}

void SessionLauncher::printProgress(double wall) const {
  const double sim = (sim_utime_ - first_sim_utime_) * 1e-6;
  const double eta = done_ > 0 ? wall * (total_ - done_) / done_ : NAN;
  std::ostringstream counters;
  for (std::size_t i = 0; i < shown_.size(); ++i)
    counters << "  " << o_.shown_counters[i].first << " " << shown_[i];
  const std::string peer = o_.peer.empty() ? "" : " / " + o_.peer + " " + peer_state_;
  // Redrawn in place on a terminal; a log file gets whole lines (see run()).
  const bool tty = stderrIsTerminal();
  std::fprintf(stderr, "%s  %s %d/%d%s  sim %.1f s (x%.1f)  %s%s  ETA %s%s", tty ? "\r" : "",
               o_.unit.c_str(), done_, total_, counters.str().c_str(), sim,
               wall > 0 ? sim / wall : 0.0, explorer_state_.c_str(), peer.c_str(),
               formatDuration(eta).c_str(), tty ? "   " : "\n");
  std::fflush(stderr);
}

std::optional<ExplorerProgress> SessionLauncher::explorerProgress() const {
  if (!seen_) return std::nullopt;
  return ExplorerProgress{done_, total_, explorer_state_};
}

std::map<std::string, int64_t> SessionLauncher::rejects() const {
  return common::rejectCounters(node_);
}

LaunchOutcome SessionLauncher::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  last_progress_ = wall0;
  while (true) {
    node_.handle(100);
    if (common::shutdownRequested()) return {"interrupted", 130};
    if (finished_) return {o_.done_reason, 0};
    if (o_.max_sim_s > 0 && first_sim_utime_ > 0 &&
        (sim_utime_ - first_sim_utime_) * 1e-6 >= o_.max_sim_s) {
      return {"simulation time limit", 0};
    }
    bool died = false;
    for (auto& c : children_) {
      if (auto how = c->poll()) {
        // tether-explorer's exit code for a full disk: the explorer's own words on it.
        if (c->name() == "tether-explorer" &&
            *how == "exit " + std::to_string(explorer_robot::kExitStorageFull)) {
          std::cerr << "\ntether-session: the explorer stopped, its disk is full:\n"
                    << c->logTail(3);
          return {"explorer's disk full", 1};
        }
        std::cerr << "\ntether-session: " << c->name() << " ended unexpectedly (" << *how
                  << "); last lines of " << c->logPath() << ":\n"
                  << c->logTail();
        died = true;
      }
    }
    if (died) return {"a child process died", 1};
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress_).count() > o_.stall_s) {
      std::cerr << "\ntether-session: no progress from the explorer for " << o_.stall_s
                << " s (state " << explorer_state_
                << (o_.peer.empty() ? "" : ", " + o_.peer + " " + peer_state_) << "); stopping\n";
      for (auto& c : children_) std::cerr << "  " << c->name() << " log tail:\n" << c->logTail(5);
      return {"stalled", 1};
    }
    // Every second on a terminal, every 10 s into a log file.
    if (now - last_print > std::chrono::seconds(stderrIsTerminal() ? 1 : 10)) {
      last_print = now;
      printProgress(std::chrono::duration<double>(now - wall0).count());
    }
  }
}

void SessionLauncher::stopAll(bool expect_clean) {
  if (children_.empty()) return;
  // The last started first; the first (the logger) after a pause, so that it records the
  // others' final messages.
  for (auto it = children_.rbegin(); it + 1 != children_.rend(); ++it) {
    const std::string how = (*it)->stop(5.0);
    if (expect_clean && how != "exit 0")
      std::cerr << "  " << (*it)->name() << " ended with " << how << "\n";
  }
  // The logger may lag behind on a loaded host: let it drain what it has received.
  const auto quiet = std::chrono::milliseconds(500);
  if (o_.recorded_log.empty()) {
    std::this_thread::sleep_for(quiet);
  } else {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    std::error_code ec;
    std::uintmax_t size = fs::file_size(o_.recorded_log, ec);
    auto changed = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() < give_up &&
           std::chrono::steady_clock::now() - changed < quiet) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const std::uintmax_t now_size = fs::file_size(o_.recorded_log, ec);
      if (!ec && now_size != size) {
        size = now_size;
        changed = std::chrono::steady_clock::now();
      }
    }
  }
  children_.front()->stop(5.0);
  children_.clear();
  log_start_.clear();
}

std::string freshSessionUrl() {
  return "udpm://239.255.76.67:" + std::to_string(pickFreeUdpPort()) + "?ttl=0";
}

std::string programDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace tether::session
