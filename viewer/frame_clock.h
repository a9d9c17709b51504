#pragma once
// When to render, in message time. Frames are due at t0 + k / fps (t0 = the first message's
// utime). A frame is rendered before the first message that lies after its stamp is applied,
// so it shows every message up to and including its stamp. Stamps in a gap without messages
// would show the same picture and are skipped (counted as dropped); a session that ends
// mid-period gets one last frame from finish(). A message far behind the latest time (more
// than `restart_after` earlier) means the session restarted: the clock starts again.

#include <cstdint>
#include <optional>

namespace tether::viewer {

class FrameClock {
 public:
  // Throws std::invalid_argument unless fps > 0.
  explicit FrameClock(double fps, int64_t restart_after_us = 10'000'000);

  struct Due {
    int64_t stamp;  // us, message time the frame shows
    int64_t index;  // k
  };
  enum class Event { kNone, kFrameDue, kRestarted };

  // Call before applying a message stamped `utime`. kFrameDue: render the state as it is now
  // (before this message) with due(). kRestarted: message time went back; the caller may clear
  // its state; the clock now starts at `utime`.
  Event beforeMessage(int64_t utime);
  const Due& due() const { return due_; }
  // At the end of a stream: the last frame, if messages were applied since the last one.
  std::optional<Due> finish();

  int64_t framesDue() const { return frames_due_; }
  int64_t framesSkipped() const { return frames_skipped_; }  // stamps without new messages
  int64_t periodUs() const { return period_us_; }
  bool started() const { return started_; }

 private:
  int64_t stampOf(int64_t k) const;
  void start(int64_t utime);

  int64_t period_us_;
  double period_exact_us_;
  int64_t restart_after_us_;
  bool started_ = false;
  bool dirty_ = false;  // messages applied since the last frame
  int64_t t0_ = 0, latest_ = 0;
  int64_t next_k_ = 0;
  Due due_{0, 0};
  int64_t frames_due_ = 0, frames_skipped_ = 0;
};

}  // namespace tether::viewer
