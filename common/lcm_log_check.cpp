#include "common/lcm_log_check.h"

#include <sys/stat.h>

#include <cstdint>

namespace tether::common {

namespace {
uint32_t bigEndian32(const unsigned char* b) {
  return (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | b[3];
}
}  // namespace

bool nextLogEventFits(std::FILE* f) {
  // As liblcm does, skip to the next sync word; then the event number (8), the timestamp (8),
  // the channel length (4) and the data length (4).
  constexpr uint32_t kSync = 0xEDA1DA01;
  constexpr long kAfterSync = 24;
  const long here = std::ftell(f);
  // The size from fstat, not from a seek to the end: that would drop the stream's read buffer,
  // and a pass over a log would make a system call per event to fill it again.
  struct stat st {};
  if (here < 0 || ::fstat(::fileno(f), &st) != 0) return false;
  const long size = static_cast<long>(st.st_size);
  uint32_t word = 0;
  int c = 0;
  while (word != kSync && (c = std::fgetc(f)) != EOF) word = (word << 8) | static_cast<uint32_t>(c);
  unsigned char h[kAfterSync];
  const long at = std::ftell(f);
  bool fits = false;
  if (word == kSync && at >= 0 && size - at >= kAfterSync &&
      std::fread(h, 1, kAfterSync, f) == static_cast<size_t>(kAfterSync)) {
    const int64_t channel = static_cast<int32_t>(bigEndian32(h + 16));
    const int64_t data = static_cast<int32_t>(bigEndian32(h + 20));
    fits = channel >= 0 && data >= 0 && channel + data <= size - at - kAfterSync;
  }
  std::fseek(f, here, SEEK_SET);
  return fits;
}

}  // namespace tether::common
