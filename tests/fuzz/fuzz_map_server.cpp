// Map-server floor plans (--floor-plan FILE): the YAML and the image it names. The input holds
// both, separated as fuzz_input.h says; the YAML's `image:` names floor.pgm to read the second.
// Errors: std::runtime_error, as occupancy/map_server_file.h documents, but not yaml-cpp's own
// exceptions (runtime_errors too) escaping unexplained.
#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "occupancy/map_server_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto parts = tether::fuzz::splitParts(tether::fuzz::asText(data, size), 2);
  tether::fuzz::writeScratchFile("floor.pgm", parts[1]);
  const std::string yaml = tether::fuzz::writeScratchFile("floor.yaml", parts[0]);
  try {
    tether::occupancy::loadMapServerFile(yaml);
  } catch (const YAML::Exception&) {
    throw;
  } catch (const std::runtime_error&) {
  }
  return 0;
}
