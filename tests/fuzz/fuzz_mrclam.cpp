// An MRCLAM dataset directory (datasets/mrclam_dataset.h) with one robot: the input holds its
// five files in the order below, separated as fuzz_input.h says. Errors: MrclamError.
#include "datasets/mrclam_dataset.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kFiles[] = {"Barcodes.dat", "Landmark_Groundtruth.dat",
                                       "Robot1_Odometry.dat", "Robot1_Measurement.dat",
                                       "Robot1_Groundtruth.dat"};
  const auto parts = tether::fuzz::splitParts(tether::fuzz::asText(data, size), 5);
  for (size_t i = 0; i < parts.size(); ++i) tether::fuzz::writeScratchFile(kFiles[i], parts[i]);
  try {
    tether::datasets::loadMrclam(tether::fuzz::scratchDir());
  } catch (const tether::datasets::MrclamError&) {
  }
  return 0;
}
