// CARMEN laser logs (datasets/carmen_log.h), read as a plain-text file by readCarmenLog.
// Errors: std::runtime_error naming the file and line.
#include <stdexcept>

#include "datasets/carmen_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("fuzz.log", tether::fuzz::asText(data, size));
  try {
    tether::datasets::readCarmenLog(file);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
