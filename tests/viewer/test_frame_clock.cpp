#include <catch2/catch.hpp>
#include <stdexcept>
#include <vector>

#include "viewer/frame_clock.h"

using tether::viewer::FrameClock;

namespace {
// Feeds message times; returns the stamps of the frames due (finish() included).
std::vector<int64_t> run(FrameClock& clock, const std::vector<int64_t>& times) {
  std::vector<int64_t> stamps;
  for (int64_t t : times) {
    if (clock.beforeMessage(t) == FrameClock::Event::kFrameDue) stamps.push_back(clock.due().stamp);
  }
  if (auto last = clock.finish()) stamps.push_back(last->stamp);
  return stamps;
}
}  // namespace

TEST_CASE("frames are due at each period of message time", "[viewer][clock]") {
  FrameClock clock(10.0);
  std::vector<int64_t> times;
  for (int i = 0; i <= 40; ++i) times.push_back(5'000'000 + i * 50'000);  // 2 s at 20 Hz
  const auto stamps = run(clock, times);
  REQUIRE(stamps.size() == 21);
  for (size_t k = 0; k < stamps.size(); ++k)
    CHECK(stamps[k] == 5'000'000 + static_cast<int64_t>(k) * 100'000);
  CHECK(clock.framesSkipped() == 0);
  CHECK(clock.framesDue() == 21);
}

TEST_CASE("a frame shows the messages up to its stamp", "[viewer][clock]") {
  FrameClock clock(10.0);
  CHECK(clock.beforeMessage(0) == FrameClock::Event::kNone);
  CHECK(clock.beforeMessage(0) == FrameClock::Event::kNone);            // same time
  CHECK(clock.beforeMessage(100'000) == FrameClock::Event::kFrameDue);  // after stamp 0
  CHECK(clock.due().stamp == 0);
  CHECK(clock.beforeMessage(100'000) == FrameClock::Event::kNone);  // at stamp 1: included in it
  CHECK(clock.beforeMessage(100'001) == FrameClock::Event::kFrameDue);
  CHECK(clock.due().stamp == 100'000);
  CHECK(clock.due().index == 1);
}

TEST_CASE("a gap in message time skips frames instead of repeating them", "[viewer][clock]") {
  FrameClock clock(10.0);
  const auto stamps = run(clock, {0, 50'000, 1'050'000, 1'100'000});
  // 0 s (before 0.05 s), 0.1 s (shows 0.05 s, drawn before 1.05 s), then the first stamp at or
  // after 1.05 s: 1.1 s. The stamps 0.2 .. 1.0 s would repeat the 0.1 s picture.
  REQUIRE(stamps.size() == 3);
  CHECK(stamps[0] == 0);
  CHECK(stamps[1] == 100'000);
  CHECK(stamps[2] == 1'100'000);
  CHECK(clock.framesSkipped() == 9);
}

TEST_CASE("message time going far back restarts the clock", "[viewer][clock]") {
  FrameClock clock(2.0, 10'000'000);
  clock.beforeMessage(100'000'000);
  CHECK(clock.beforeMessage(95'000'000) == FrameClock::Event::kNone);  // 5 s back: late message
  CHECK(clock.beforeMessage(1'000'000) == FrameClock::Event::kRestarted);
  CHECK(clock.beforeMessage(1'600'000) == FrameClock::Event::kFrameDue);
  CHECK(clock.due().stamp == 1'000'000);
}

TEST_CASE("non-integer periods do not drift", "[viewer][clock]") {
  FrameClock clock(3.0);
  std::vector<int64_t> times;
  for (int i = 0; i <= 300; ++i) times.push_back(i * 10'000);  // 3 s
  const auto stamps = run(clock, times);
  REQUIRE(stamps.size() == 10);
  CHECK(stamps.back() == 3'000'000);
  CHECK(stamps[1] == 333'333);
}

TEST_CASE("frame clock rejects a non-positive rate and finishes only once", "[viewer][clock]") {
  CHECK_THROWS_AS(FrameClock(0.0), std::invalid_argument);
  CHECK_THROWS_AS(FrameClock(-1.0), std::invalid_argument);
  FrameClock clock(10.0);
  CHECK_FALSE(clock.finish().has_value());  // no message, no frame
  clock.beforeMessage(7);
  CHECK(clock.finish().has_value());
  CHECK_FALSE(clock.finish().has_value());
}
