#pragma once
// JSON form of an MRCLAM evaluation (header-only: users link nlohmann_json themselves; the
// tether_datasets library does not depend on it). Used by `tether-mrclam eval` and
// `tether-bench mrclam`.

#include <nlohmann/json.hpp>

#include "datasets/mrclam_evaluation.h"

namespace tether::datasets {

inline nlohmann::json methodJson(const MethodErrors& m, bool with_nees) {
  nlohmann::json j{{"position_rmse_m", m.position_rmse_m},
                   {"heading_rmse_rad", m.heading_rmse_rad},
                   {"samples", m.samples}};
  if (with_nees) {
    j["mean_nees"] = m.mean_nees;
    j["nees_within_95"] = m.nees_within_95;
    j["accepted"] = m.counts.accepted;
    j["rejected"] = m.counts.rejected;
  }
  return j;
}

// `robots`: one object per robot with the headline keys (odometry_rmse_m, tether_rmse_m,
// landmark_rmse_m, cooperative_rmse_m, rejected = gate rejections summed over (b), (c), (d))
// and the details; the means over the robots; the noise models used.
inline nlohmann::json evaluationJson(const MrclamEvalResult& r) {
  nlohmann::json robots = nlohmann::json::array();
  double sums[4] = {0, 0, 0, 0};
  for (const auto& rr : r.robots) {
    nlohmann::json j;
    j["name"] = rr.name;
    j["odometry_rmse_m"] = rr.odometry.position_rmse_m;
    j["tether_rmse_m"] = rr.tether_mean.position_rmse_m;
    j["landmark_rmse_m"] = rr.landmark.position_rmse_m;
    j["cooperative_rmse_m"] = rr.cooperative.position_rmse_m;
    j["rejected"] = rr.tether_mean.counts.rejected + rr.landmark.counts.rejected +
                    rr.cooperative.counts.rejected;
    j["odometry_heading_rmse_rad"] = rr.odometry.heading_rmse_rad;
    j["tether_heading_rmse_rad"] = rr.tether_mean.heading_rmse_rad;
    j["landmark_heading_rmse_rad"] = rr.landmark.heading_rmse_rad;
    j["cooperative_heading_rmse_rad"] = rr.cooperative.heading_rmse_rad;
    j["tether_nees"] = rr.tether_mean.mean_nees;
    j["landmark_nees"] = rr.landmark.mean_nees;
    j["cooperative_nees"] = rr.cooperative.mean_nees;
    j["tether_rejected"] = rr.tether_mean.counts.rejected;
    j["landmark_rejected"] = rr.landmark.counts.rejected;
    j["cooperative_rejected"] = rr.cooperative.counts.rejected;
    nlohmann::json by_base = nlohmann::json::array();
    for (const auto& t : rr.tether_by_base) {
      by_base.push_back(t ? nlohmann::json(methodJson(*t, true)) : nlohmann::json());
    }
    j["tether_by_base"] = by_base;
    j["landmark"] = methodJson(rr.landmark, true);
    j["cooperative"] = methodJson(rr.cooperative, true);
    sums[0] += rr.odometry.position_rmse_m;
    sums[1] += rr.tether_mean.position_rmse_m;
    sums[2] += rr.landmark.position_rmse_m;
    sums[3] += rr.cooperative.position_rmse_m;
    robots.push_back(j);
  }
  const double n = r.robots.empty() ? 1.0 : double(r.robots.size());
  nlohmann::json out;
  out["robots"] = robots;
  out["mean_odometry_rmse_m"] = sums[0] / n;
  out["mean_tether_rmse_m"] = sums[1] / n;
  out["mean_landmark_rmse_m"] = sums[2] / n;
  out["mean_cooperative_rmse_m"] = sums[3] / n;
  out["duration_s"] = r.duration_s;
  out["misreads"] = r.misreads;
  out["range_sigma_m"] = r.measurement.range_sigma_m;
  out["bearing_sigma_rad"] = r.measurement.bearing_sigma_rad;
  out["range_median_residual_m"] = r.measurement.range_bias_m;
  out["bearing_median_residual_rad"] = r.measurement.bearing_bias_rad;
  out["odometry_noise"] = {{"forward_per_m", r.odometry.forward_per_m},
                           {"forward_per_rad", r.odometry.forward_per_rad},
                           {"lateral_per_m", r.odometry.lateral_per_m},
                           {"heading_per_m", r.odometry.heading_per_m},
                           {"heading_per_rad", r.odometry.heading_per_rad}};
  return out;
}

}  // namespace tether::datasets
