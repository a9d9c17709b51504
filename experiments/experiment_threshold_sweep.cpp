#include "experiments/experiment_threshold_sweep.h"

#include "session/gnuplot.h"

namespace tether::experiments {

std::vector<ThresholdPoint> sweepRatioThreshold(const std::vector<PositionTrial>& trials,
                                                const std::vector<double>& thresholds) {
  std::vector<ThresholdPoint> out;
  for (double th : thresholds) {
    ThresholdPoint p;
    p.threshold = th;
    std::vector<common::Pose2> est, ref;
    for (const auto& t : trials) {
      const bool accepted = t.vision.passes_except_ratio && t.vision.log_likelihood_ratio >= th;
      if (!accepted) {
        ++p.rejected;
      } else if (t.tracker.explorer) {
        est.push_back(t.vision.pose);
        ref.push_back(t.tracker.explorer->pose);
      }
    }
    p.vs_tracker = errorStats(est, ref);
    out.push_back(p);
  }
  return out;
}

std::vector<ThresholdPoint> sweepPeerInliers(const std::vector<PositionTrial>& trials,
                                             const std::vector<double>& min_inliers,
                                             double max_rms_px) {
  std::vector<ThresholdPoint> out;
  for (double th : min_inliers) {
    ThresholdPoint p;
    p.threshold = th;
    std::vector<common::Pose2> est, ref;
    for (const auto& t : trials) {
      if (!t.peer) continue;
      const bool accepted =
          t.peer->inliers > 0 && t.peer->inliers >= th && t.peer->rms_px <= max_rms_px;
      if (!accepted) {
        ++p.rejected;
      } else if (t.tracker.explorer) {
        est.push_back(t.peer->pose);
        ref.push_back(t.tracker.explorer->pose);
      }
    }
    p.vs_tracker = errorStats(est, ref);
    out.push_back(p);
  }
  return out;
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
