#include "bench/detection_tally.h"

#include <algorithm>
#include <cmath>

#include "common/angle.h"

namespace tether::bench {

bool DetectionTally::add(const tracker::TrackerResult& r, const common::Pose2& truth,
                         double max_pos_m, double max_head_rad) {
  ++frames;
  if (!r) {
    ++missed_by_reason[r.reason];
    return false;
  }
  const double ep = (r.detection->target.translation() - truth.translation()).norm();
  const double eh = std::abs(common::angleDiff(r.detection->target.theta, truth.theta));
  if (ep > max_pos_m || eh > max_head_rad) {
    ++false_detections;
    return false;
  }
  ++detected;
  qualities.push_back(r.detection->quality);
  se_pos += ep * ep;
  se_head += eh * eh;
  worst_pos = std::max(worst_pos, ep);
  worst_head = std::max(worst_head, eh);
  return true;
}

void DetectionTally::merge(const DetectionTally& o) {
  frames += o.frames;
  detected += o.detected;
  false_detections += o.false_detections;
  se_pos += o.se_pos;
  se_head += o.se_head;
  worst_pos = std::max(worst_pos, o.worst_pos);
  worst_head = std::max(worst_head, o.worst_head);
  seconds += o.seconds;
  for (const auto& [k, v] : o.missed_by_reason) missed_by_reason[k] += v;
  qualities.insert(qualities.end(), o.qualities.begin(), o.qualities.end());
}

nlohmann::json DetectionTally::json(const std::string& unit) const {
  const double n = std::max(detected, 1);
  nlohmann::json j;
  j[unit] = frames;
  j["detection_rate"] = frames ? double(detected) / frames : 0.0;
  j["false_detections"] = false_detections;
  j["position_rms_cm"] = 100.0 * std::sqrt(se_pos / n);
  j["heading_rms_deg"] = common::rad2deg(std::sqrt(se_head / n));
  j["position_max_cm"] = 100.0 * worst_pos;
  j["heading_max_deg"] = common::rad2deg(worst_head);
  j[unit + "_per_s"] = seconds > 0 ? frames / seconds : 0.0;
  j["missed_by_reason"] = missed_by_reason;
  // How low a correct detection's quality goes: what a threshold on it would cost.
  std::vector<double> q = qualities;
  std::sort(q.begin(), q.end());
  auto at = [&](double f) { return q.empty() ? 0.0 : q[static_cast<size_t>(f * (q.size() - 1))]; };
  j["quality_quantiles"] = {
      {"min", at(0.0)}, {"p01", at(0.01)}, {"p05", at(0.05)}, {"p50", at(0.5)}};
  return j;
}

}  // namespace tether::bench
