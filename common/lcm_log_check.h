#pragma once
// A check before each lcm::LogFile::readNextEvent: liblcm allocates the channel and data sizes an
// event header announces before reading them, so one damaged header in a log can make a reader
// allocate gigabytes. The readers of tether's logs stop (or resynchronise) instead.

#include <cstdio>

namespace tether::common {

// True when the next event header from the current position of `f` (an LCM log; liblcm skips
// to the next sync word, and so does this) announces a channel and data that fit in the bytes
// left in the file. The position is left unchanged.
bool nextLogEventFits(std::FILE* f);

}  // namespace tether::common
