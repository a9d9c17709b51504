#pragma once
// Summary statistics of position errors between estimates and a reference (the tracker's
// estimate, as the paper does, or the truth), in centimetres as the paper reports them.

#include <nlohmann/json.hpp>
#include <vector>

#include "common/pose2.h"

namespace tether::experiments {

struct ErrorStats {
  int n = 0;
  double mean_cm = 0.0;    // mean Euclidean position error
  double mean_x_cm = 0.0;  // mean |dx|
  double mean_y_cm = 0.0;  // mean |dy|
  double median_cm = 0.0;
  double rms_cm = 0.0;
  double min_cm = 0.0, max_cm = 0.0;
  double mean_heading_deg = 0.0;  // mean |dtheta|
};

// Statistics over the pairs (estimates[i], references[i]); sizes must agree (throws
// std::invalid_argument otherwise). Empty input gives n = 0 and zeros.
ErrorStats errorStats(const std::vector<common::Pose2>& estimates,
                      const std::vector<common::Pose2>& references);

// Position error in cm.
double positionErrorCm(const common::Pose2& a, const common::Pose2& b);

nlohmann::json toJson(const ErrorStats& s);

}  // namespace tether::experiments
