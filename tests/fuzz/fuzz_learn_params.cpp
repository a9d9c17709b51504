// tether-learn --params (learning/learn_params_reader.h). Errors: common::ParamError.
#include "common/param_reader.h"
#include "learning/learn_params_reader.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("learn.yaml", tether::fuzz::asText(data, size));
  try {
    tether::learning::readLearnParams(file);
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
