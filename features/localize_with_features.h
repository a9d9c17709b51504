#pragma once
// tether-localize --method features: the structure-based peer in the program's file and --lcm
// modes, with the landmark method's JSON keys (feature_fix_json.h) and VISUAL_FIX messages.
// Part of the tether-localize program (it uses LCM), not of the library.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "features/feature_localizer.h"

namespace tether::features {

struct FeatureLocalizeRun {
  std::string map_file;
  std::vector<std::string> images;
  std::optional<double> heading_hint;
  bool lcm = false;
  std::string url, prefix;
  std::string solver = "planar_attitude";
  FeatureLocalizerParams params;
};

// The peer's own options (--solver, --min-inliers, --max-rms-px), stored into `run`.
void addFeatureOptions(CLI::App& app, FeatureLocalizeRun* run);

// Prints one JSON object per image (file mode) or serves EXPLORER_CAMERA -> VISUAL_FIX. Returns
// the process exit code (2 when an image could not be read).
int runFeatureLocalize(FeatureLocalizeRun run);

}  // namespace tether::features
