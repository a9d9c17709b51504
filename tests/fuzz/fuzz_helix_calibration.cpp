// The helix tracker's look-up table (tracker/helix_calibration*.yaml, tether-base
// --helix-calibration), through HelixCalibration::fromYaml. Errors: common::ParamError.
#include "common/param_reader.h"
#include "tests/fuzz/fuzz_input.h"
#include "tracker/helix_calibration.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tether::tracker::HelixCalibration::fromYaml(tether::fuzz::asText(data, size), "helix.yaml");
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
