#include "viewer/frame_clock.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::viewer {

FrameClock::FrameClock(double fps, int64_t restart_after_us) : restart_after_us_(restart_after_us) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("frame rate " + std::to_string(fps) + ": expected > 0");
  }
  period_exact_us_ = 1e6 / fps;
  period_us_ = static_cast<int64_t>(std::llround(period_exact_us_));
}

int64_t FrameClock::stampOf(int64_t k) const {
  // From the exact period, so that stamps do not drift at rates like 3 fps.
  return t0_ + static_cast<int64_t>(std::llround(period_exact_us_ * static_cast<double>(k)));
}

void FrameClock::start(int64_t utime) {
  started_ = true;
  t0_ = latest_ = utime;
  next_k_ = 0;
  dirty_ = true;
}

FrameClock::Event FrameClock::beforeMessage(int64_t utime) {
  if (!started_) {
    start(utime);
    return Event::kNone;
  }
  if (utime + restart_after_us_ < latest_) {
    start(utime);
    return Event::kRestarted;
  }
  Event event = Event::kNone;
  if (utime > stampOf(next_k_) && dirty_) {
    due_ = {stampOf(next_k_), next_k_};
    ++frames_due_;
    // The next frame is the first stamp at or after this message.
    const int64_t k_next =
        static_cast<int64_t>(std::ceil(static_cast<double>(utime - t0_) / period_exact_us_ - 1e-9));
    int64_t k = std::max(k_next, next_k_ + 1);
    while (stampOf(k) < utime) ++k;  // rounding guard
    frames_skipped_ += k - next_k_ - 1;
    next_k_ = k;
    event = Event::kFrameDue;
  }
  if (utime > latest_) latest_ = utime;
  dirty_ = true;
  return event;
}

std::optional<FrameClock::Due> FrameClock::finish() {
  if (!started_ || !dirty_) return std::nullopt;
  dirty_ = false;
  ++frames_due_;
  due_ = {stampOf(next_k_), next_k_};
  return due_;
}

}  // namespace tether::viewer
