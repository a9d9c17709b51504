// Site files (tether-base --site, planner/site_file.h). Errors: common::ParamError.
#include "common/param_reader.h"
#include "planner/site_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    tether::planner::siteFromYaml(tether::fuzz::asText(data, size), "site.yaml");
  } catch (const tether::common::ParamError&) {
  }
  return 0;
}
