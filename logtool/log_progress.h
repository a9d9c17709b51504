#pragma once
// Progress of a pass over a long log on stderr: on a terminal one line redrawn in place, into a
// file a line per quarter. Logs smaller than kQuietBytes read in well under a second and show
// nothing.

#include <chrono>
#include <functional>
#include <string>

namespace tether::logtool {

// Called with the bytes read so far and the file's size.
using ProgressFn = std::function<void(long done, long total)>;

class LogProgress {
 public:
  static constexpr long kQuietBytes = 64L << 20;

  // `verb` starts the line ("info", "cut"); disabled, it prints nothing.
  LogProgress(std::string verb, bool enabled);
  void operator()(long done, long total);
  ProgressFn fn() {
    return [this](long done, long total) { (*this)(done, total); };
  }

 private:
  std::string verb_;
  bool enabled_, tty_;
  int last_quarter_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace tether::logtool
