// tether-localize --params and tether-session --localize-params (landmarks/
// localizer_params_reader.h). Errors: common::ParamError (keys, types and ranges).
#include "common/param_reader.h"
#include "localization/localizer_params_reader.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tether::fuzz::writeScratchFile("localizer.yaml", tether::fuzz::asText(data, size));
  try {
    tether::localization::readLocalizerParams(file);
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
