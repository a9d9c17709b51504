#pragma once
// Whether estimates' covariances cover their errors: the NEES e' P^-1 e (fusion/consistency.h)
// of each (x, y, heading) error against a reference, summarized by its median and by the share
// under the chi-square bound (3 dof) that a consistent estimator stays under 95 % of the time.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "common/pose2.h"

namespace tether::experiments {

struct ConsistencyStats {
  int n = 0;
  double median_nees = 0.0;      // a consistent estimator: 2.37
  double share_within_95 = 0.0;  // ... 0.95
  double bound_95 = 0.0;         // the chi-square 95 % quantile, 3 dof (7.81)
};

// Over the triples (estimates[i], covariances[i], references[i]); sizes must agree (throws
// std::invalid_argument otherwise). A covariance that is not positive definite counts as
// outside the bound. Empty input gives n = 0.
ConsistencyStats consistencyStats(const std::vector<common::Pose2>& estimates,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const std::vector<common::Pose2>& references);

nlohmann::json toJson(const ConsistencyStats& s);

}  // namespace tether::experiments
