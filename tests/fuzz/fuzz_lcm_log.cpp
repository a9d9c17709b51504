// LCM log files as tether's tools read them: tether-learn's CAPTURE reader
// (learning/capture_log_reader.h), the report's session log (session/session_log.h) and
// the reader every tool shares, which steps over damage (common/lcm_log_reader.h). The input is the
// log file. Errors: TrainingSetError (no usable capture) and std::runtime_error from the
// file-opening checks of the other two; an undecodable or damaged event is counted, never thrown.
#include <stdexcept>

#include "common/lcm_log_reader.h"
#include "learning/capture_log_reader.h"
#include "session/session_log.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("fuzz.lcmlog", tether::fuzz::asText(data, size));
  try {
    tether::learning::CaptureLogStats stats;
    tether::learning::loadCaptureLog(file, "CAPTURE", &stats);
  } catch (const tether::learning::TrainingSetError&) {
  }
  tether::session::readSessionLog(file);
  tether::common::LcmLogReader reader(file);
  while (reader.next()) {
  }
  return 0;
}
