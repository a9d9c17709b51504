// World files (sim/worlds/*.yaml): walls, boxes, rooms, robots, the laser, cameras, timing and
// scene variants, through sim::worldFromYaml. Errors: common::ParamError.
#include "common/param_reader.h"
#include "sim/world.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tether::sim::worldFromYaml(tether::fuzz::asText(data, size), "fuzz.yaml");
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
