#include "experiments/experiment_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::experiments {

double positionErrorCm(const common::Pose2& a, const common::Pose2& b) {
  return 100.0 * (a.translation() - b.translation()).norm();
}

ErrorStats errorStats(const std::vector<common::Pose2>& estimates,
                      const std::vector<common::Pose2>& references) {
  if (estimates.size() != references.size()) {
    throw std::invalid_argument("errorStats: " + std::to_string(estimates.size()) +
                                " estimates but " + std::to_string(references.size()) +
                                " references");
  }
  ErrorStats s;
  s.n = static_cast<int>(estimates.size());
  if (s.n == 0) return s;
  std::vector<double> e;
  double sq = 0.0;
  for (size_t i = 0; i < estimates.size(); ++i) {
    const double d = positionErrorCm(estimates[i], references[i]);
    e.push_back(d);
    sq += d * d;
    s.mean_x_cm += 100.0 * std::abs(estimates[i].x - references[i].x);
    s.mean_y_cm += 100.0 * std::abs(estimates[i].y - references[i].y);
    s.mean_heading_deg +=
        std::abs(common::rad2deg(common::angleDiff(estimates[i].theta, references[i].theta)));
  }
  const double n = s.n;
  s.mean_x_cm /= n;
  s.mean_y_cm /= n;
  s.mean_heading_deg /= n;
  for (double d : e) s.mean_cm += d / n;
  s.rms_cm = std::sqrt(sq / n);
  std::sort(e.begin(), e.end());
  s.min_cm = e.front();
  s.max_cm = e.back();
  s.median_cm = e.size() % 2 ? e[e.size() / 2] : 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);
  return s;
}

nlohmann::json toJson(const ErrorStats& s) {
  return {{"n", s.n},
          {"mean_cm", s.mean_cm},
          {"mean_x_cm", s.mean_x_cm},
          {"mean_y_cm", s.mean_y_cm},
          {"median_cm", s.median_cm},
          {"rms_cm", s.rms_cm},
          {"min_cm", s.min_cm},
          {"max_cm", s.max_cm},
          {"mean_heading_deg", s.mean_heading_deg}};
}

}  // namespace tether::experiments
