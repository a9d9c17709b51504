#pragma once
// Rejected one-view estimates, and how many of them no localizer could have placed: the map
// had nothing in view at the true pose, or the image had nothing to match.

#include <nlohmann/json.hpp>

#include "localization/map_localizer.h"

namespace tether::experiments {

// A view with fewer landmarks of the map in view at its true pose is "unmapped": the map has
// nothing there to localize it with (blank walls, a wall too near, the tracker's blind spots).
constexpr int kMinMapLandmarks = 5;

struct Rejections {
  int rejected = 0;
  int unmapped = 0;     // of them, views the map had < kMinMapLandmarks for
  int featureless = 0;  // of them, blank views (LocalizationResult::featureless)

  // Counts `r` if it was rejected; `at_truth`: the map's landmarks in view at the true pose.
  void count(const localization::LocalizationResult& r, int at_truth) {
    if (r.accepted) return;
    ++rejected;
    unmapped += at_truth < kMinMapLandmarks;
    featureless += r.featureless;
  }
};

// {"rejected", "rejected_unmapped", "rejected_featureless"}, to merge into a summary's object.
inline nlohmann::json toJson(const Rejections& r) {
  return {{"rejected", r.rejected},
          {"rejected_unmapped", r.unmapped},
          {"rejected_featureless", r.featureless}};
}

}  // namespace tether::experiments
