// The trackers' parameter files: tether-base --params (laser three-plane tracker) and
// --helix-params (helix tracker, also tether-calibrate-helix --params), each read and finished
// as the programs do. Errors: common::ParamError.
#include "common/param_reader.h"
#include "tests/fuzz/fuzz_input.h"
#include "tracker/helix_tracker.h"
#include "tracker/laser_target_tracker.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = tether::fuzz::asText(data, size);
  try {
    tether::common::ParamReader r = tether::common::ParamReader::fromString(text, "laser.yaml");
    tether::tracker::LaserTrackerParams laser;
    laser.read(r);
    r.finish();
  } catch (const tether::common::ParamError&) {
  }
  try {
    tether::common::ParamReader r = tether::common::ParamReader::fromString(text, "helix.yaml");
    tether::tracker::HelixTrackerParams helix;
    helix.read(r);
    r.finish();
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
