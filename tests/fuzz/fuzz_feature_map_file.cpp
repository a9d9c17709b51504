// The feature map file of the structure-based peer (features/README.md) through
// features::parseFeatureMap. Errors: FeatureMapFileError.
#include "features/feature_map_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tether::features::parseFeatureMap(tether::fuzz::asBytes(data, size), "fuzz.tfm");
  } catch (const tether::features::FeatureMapFileError&) {
  }
  return 0;
}
