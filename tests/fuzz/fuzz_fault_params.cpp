// tether-session --faults FILE.yaml (relay/fault_params.h): probabilities, times, the outage
// text and the channel regex. Errors: common::ParamError.
#include "common/param_reader.h"
#include "relay/fault_params.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("faults.yaml", tether::fuzz::asText(data, size));
  try {
    tether::relay::readFaultsFile(file);
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
