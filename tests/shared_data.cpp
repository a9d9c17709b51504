#include "tests/shared_data.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

namespace tether::testing {

std::string sharedDataDir() { return TETHER_SHARED_DATA; }

bool requireSharedData(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(sharedDataDir()) / relative;
  if (std::filesystem::exists(p)) return true;
  const char* req = std::getenv("TETHER_REQUIRE_SHARED_DATA");
  const std::string msg = "real data not found at " + p.string();
  if (req && std::string(req) == "1") FAIL(msg + " (TETHER_REQUIRE_SHARED_DATA=1)");
  WARN("SKIPPED: " + msg);
  return false;
}

}  // namespace tether::testing
