// The landmark map file (docs/MAP_FORMAT.md) through landmarks::parseMap. Errors: MapFileError.
#include "landmarks/map_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tether::landmarks::parseMap(tether::fuzz::asBytes(data, size), "fuzz.tlm");
  } catch (const tether::landmarks::MapFileError&) {
  }
  return 0;
}
