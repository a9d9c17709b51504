#pragma once
// Access to ../shared/data for tests labelled `realdata`. Where the folder is absent the test
// reports itself skipped with the reason, unless TETHER_REQUIRE_SHARED_DATA=1 (CI), which makes
// the absence a failure.

#include <string>

namespace tether::testing {

// The shared data folder (configured at build time).
std::string sharedDataDir();
// True if `relative` exists under it. Otherwise prints why the test is skipped, or fails the
// test when TETHER_REQUIRE_SHARED_DATA=1. Use: if (!requireSharedData("mrclam/Dataset7")) return;
bool requireSharedData(const std::string& relative);

}  // namespace tether::testing
