#include "experiments/experiment_consistency.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "fusion/chi_square.h"

namespace tether::experiments {

ConsistencyStats consistencyStats(const std::vector<common::Pose2>& estimates,
                                  const std::vector<Eigen::Matrix3d>& covariances,
                                  const std::vector<common::Pose2>& references) {
  if (estimates.size() != covariances.size() || estimates.size() != references.size()) {
    throw std::invalid_argument("consistencyStats: " + std::to_string(estimates.size()) +
                                " estimates, " + std::to_string(covariances.size()) +
                                " covariances, " + std::to_string(references.size()) +
                                " references");
  }
  ConsistencyStats s;
  s.bound_95 = fusion::chiSquareQuantile(0.95, 3);
  s.n = static_cast<int>(estimates.size());
  if (s.n == 0) return s;
  std::vector<double> nees;
  int within = 0;
  for (size_t i = 0; i < estimates.size(); ++i) {
    const Eigen::Vector3d e = common::poseError(estimates[i], references[i]);
    const Eigen::LLT<Eigen::Matrix3d> llt(covariances[i]);
    const double d = llt.info() == Eigen::Success ? e.dot(llt.solve(e))
                                                  : std::numeric_limits<double>::infinity();
    nees.push_back(d);
    within += d <= s.bound_95;
  }
  std::sort(nees.begin(), nees.end());
  const size_t m = nees.size() / 2;
  s.median_nees = nees.size() % 2 ? nees[m] : 0.5 * (nees[m - 1] + nees[m]);
  s.share_within_95 = static_cast<double>(within) / s.n;
  return s;
}

nlohmann::json toJson(const ConsistencyStats& s) {
  return {{"n", s.n},
          {"median_nees", s.median_nees},
          {"share_within_95", s.share_within_95},
          {"bound_95", s.bound_95}};
}

}  // namespace tether::experiments
