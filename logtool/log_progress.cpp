#include "logtool/log_progress.h"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace tether::logtool {

LogProgress::LogProgress(std::string verb, bool enabled)
    : verb_(std::move(verb)), enabled_(enabled), tty_(::isatty(::fileno(stderr)) != 0) {}

void LogProgress::operator()(long done, long total) {
  if (!enabled_ || finished_ || total < kQuietBytes) return;
  const int pct = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total));
  const bool last = done >= total;
  if (tty_) {
    const auto now = std::chrono::steady_clock::now();
    if (!last && now - last_draw_ < std::chrono::milliseconds(200)) return;
    last_draw_ = now;
  } else if (pct / 25 == last_quarter_ && !last) {
    return;
  }
  last_quarter_ = pct / 25;
  std::fprintf(stderr, "%stether-log %s: %3d%% (%ld of %ld MB)%s", tty_ ? "\r" : "", verb_.c_str(),
               pct, done >> 20, total >> 20, tty_ && !last ? "" : "\n");
  std::fflush(stderr);
  finished_ = last;
}

}  // namespace tether::logtool
