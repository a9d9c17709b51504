// Camera calibration files (tether-calibrate-camera's output, OpenCV FileStorage YAML), read by
// tether-learn / tether-localize --calibration. Errors: common::CalibrationError.
#include "common/camera_calibration.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("camera.yaml", tether::fuzz::asText(data, size));
  try {
    tether::common::loadCalibration(file);
  } catch (const tether::common::CalibrationError&) {
  }
  return 0;
}
