#include "experiments/experiment_threshold_sweep.h"

#include "session/gnuplot.h"

namespace tether::experiments {

namespace {

// At each threshold: the trials `accepted` takes, their `pose` against the tracker's; the others
// of those that `counts` are rejected.
template <class Counts, class Accepted, class PoseOf>
std::vector<ThresholdPoint> sweep(const std::vector<PositionTrial>& trials,
                                  const std::vector<double>& thresholds, Counts counts,
                                  Accepted accepted, PoseOf pose) {
  std::vector<ThresholdPoint> out;
  for (double th : thresholds) {
    ThresholdPoint p;
    p.threshold = th;
    std::vector<common::Pose2> est, ref;
    for (const auto& t : trials) {
      if (!counts(t)) continue;
      if (!accepted(t, th)) {
        ++p.rejected;
      } else if (t.tracker.explorer) {
        est.push_back(pose(t));
        ref.push_back(t.tracker.explorer->pose);
      }
    }
    p.vs_tracker = errorStats(est, ref);
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<ThresholdPoint> sweepRatioThreshold(const std::vector<PositionTrial>& trials,
                                                const std::vector<double>& thresholds) {
  return sweep(
      trials, thresholds, [](const PositionTrial&) { return true; },
      [](const PositionTrial& t, double th) {
        return t.vision.passes_except_ratio && t.vision.log_likelihood_ratio >= th;
      },
      [](const PositionTrial& t) { return t.vision.pose; });
}

std::vector<ThresholdPoint> sweepPeerInliers(const std::vector<PositionTrial>& trials,
                                             const std::vector<double>& min_inliers,
                                             double max_rms_px) {
  return sweep(
      trials, min_inliers, [](const PositionTrial& t) { return t.peer.has_value(); },
      [max_rms_px](const PositionTrial& t, double th) {
        return t.peer->inliers > 0 && t.peer->inliers >= th && t.peer->rms_px <= max_rms_px;
      },
      [](const PositionTrial& t) { return t.peer->pose; });
}

nlohmann::json toJson(const std::vector<ThresholdPoint>& sweep) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : sweep) {
    a.push_back(
        {{"threshold", p.threshold},
         {"rejected", p.rejected},
         {"accepted", p.vs_tracker.n},
         {"mean_cm", p.vs_tracker.n ? nlohmann::json(p.vs_tracker.mean_cm) : nlohmann::json()},
         {"max_cm", p.vs_tracker.n ? nlohmann::json(p.vs_tracker.max_cm) : nlohmann::json()}});
  }
  return a;
}

bool plotThresholdSweep(const std::vector<ThresholdPoint>& sweep, int paper_rejected,
                        double paper_mean_cm, const std::string& png, std::string* error) {
  session::Chart c;
  c.title = "Likelihood-ratio threshold: rejected vs mean error (one view)";
  c.xlabel = "rejected estimates";
  c.ylabel = "mean error against the tracker (cm)";
  session::Series s{"this localizer, thresholds " +
                        std::to_string(static_cast<int>(sweep.front().threshold)) + " to " +
                        std::to_string(static_cast<int>(sweep.back().threshold)),
                    {},
                    "linespoints lw 2 pt 7 ps 0.7"};
  for (const auto& p : sweep) {
    if (p.vs_tracker.n) s.points.push_back({static_cast<double>(p.rejected), p.vs_tracker.mean_cm});
  }
  c.series.push_back(s);
  if (paper_rejected >= 0) {
    c.series.push_back(
        {"paper", {{static_cast<double>(paper_rejected), paper_mean_cm}}, "points pt 5 ps 2"});
  }
  return session::plotChart(c, png, error);
}

}  // namespace tether::experiments
