#include "experiments/experiment_report.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "common/angle.h"
#include "fusion/visual_fix_noise.h"

namespace tether::experiments {

namespace {

std::string num(double v, int prec = 1) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

// "four views fused", or the mean count when the map lacks some direction.
std::string fusedViewsLabel(const PositionSummary& s) {
  return std::abs(s.mean_views_fused - 4.0) < 1e-9
             ? std::string("four views fused")
             : num(s.mean_views_fused, 1) + " views fused (mean)";
}

std::string paperValue(const ExperimentSpec& spec, const std::string& key, int prec = 1) {
  const PaperFigure* f = paperFigure(spec, key);
  return f ? num(f->value, prec) : "–";
}

void header(std::ostringstream& md, const ExperimentSpec& spec, const ReportContext& ctx) {
  md << "# " << spec.title << "\n\n";
  md << "- world `" << ctx.world << "`, sensor profile `" << sim::sensorProfileName(spec.profile)
     << "`";
  for (const auto& off : spec.sensors_off) md << " without `" << off << "`";
  md << ", localization in the `" << spec.scene << "` scene, seed-spreader spacing "
     << num(100 * spec.spacing, 0) << " cm, " << spec.headings
     << " capture heading(s); mapping session `" << ctx.session_dir << "`";
  if (!ctx.session_stopped.empty()) md << " (stopped: " << ctx.session_stopped << ")";
  md << "\n";
  md << "- map `" << ctx.map_file << "`: " << ctx.landmarks << " landmarks learned from "
     << ctx.training_images << " images";
  if (!ctx.landmarks_by_heading.empty()) {
    md << " (";
    for (size_t i = 0; i < ctx.landmarks_by_heading.size(); ++i) {
      md << (i ? ", " : "") << ctx.landmarks_by_heading[i].second << " at "
         << num(common::rad2deg(ctx.landmarks_by_heading[i].first), 0) << "°";
    }
    md << ")";
  }
  if (!ctx.calibration.empty())
    md << "; the images undistorted with the explorer camera's calibration (" << ctx.calibration
       << ")";
  md << "\n- seed " << spec.seed << (spec.quick ? " (quick version)" : "") << "\n";
  if (!spec.localizer_params_file.empty())
    md << "- localizer parameters from `" << spec.localizer_params_file << "` (not the defaults)\n";
  for (const auto& w : ctx.warnings) md << "- **warning:** " << w << "\n";
  md << "\n";
}

void statsRow(std::ostringstream& md, const std::string& name, const ErrorStats& s,
              const std::string& rejected) {
  md << "| " << name << " | " << s.n << " | " << rejected << " | " << (s.n ? num(s.mean_cm) : "–")
     << " | " << (s.n ? num(s.mean_x_cm) : "–") << " | " << (s.n ? num(s.mean_y_cm) : "–") << " | "
     << (s.n ? num(s.median_cm) : "–") << " | " << (s.n ? num(s.min_cm, 2) : "–") << " | "
     << (s.n ? num(s.max_cm) : "–") << " | " << (s.n ? num(s.mean_heading_deg, 2) : "–") << " |\n";
}

const char* kStatsHeader =
    "| estimate | n | rejected | mean (cm) | mean \\|x\\| (cm) | mean \\|y\\| (cm) | median (cm) "
    "| min (cm) | max (cm) | mean \\|θ\\| (°) |\n"
    "|---|---|---|---|---|---|---|---|---|---|\n";

// One view in each direction the robot faced, alone (beyond the paper, which evaluated one).
void directionRows(std::ostringstream& md, const PositionSummary& s, bool truth) {
  for (const auto& d : s.by_direction) {
    statsRow(md,
             "vision, one view looking at " + num(common::rad2deg(d.heading), 0) +
                 "° (beyond the paper)",
             truth ? d.vs_truth : d.vs_tracker,
             std::to_string(d.rejections.rejected) + " of " + std::to_string(d.views));
  }
}

// The paper's rejected views were "very close to the wall it was facing": view 0's results by
// the distance from the camera to the wall or box it faces.
void facingDistanceTable(std::ostringstream& md, const PositionSummary& s) {
  if (s.by_facing_distance.empty()) return;
  md << "\n## Where one view fails: the distance to the wall faced\n\n"
     << "View 0 of every position by the distance from the camera to the wall or box it faces. "
        "The paper's rejected views were \"very close to the wall it was facing\"; close to a "
        "wall the image holds a small patch of it, whose features change too much over the "
        "training spacing to be tracked into landmarks.\n\n"
     << "| distance faced | positions | rejected | of them unmapped | of them featureless | "
        "mean error of the accepted, vs tracker (cm) |\n|---|---|---|---|---|---|\n";
  for (const auto& b : s.by_facing_distance) {
    const std::string range =
        std::isfinite(b.to_m) ? (b.from_m > 0 ? num(b.from_m, 1) + "–" : std::string("under ")) +
                                    num(b.to_m, 1) + " m"
                              : num(b.from_m, 1) + " m or more";
    md << "| " << range << " | " << b.views << " | " << b.rejections.rejected << " | "
       << b.rejections.unmapped << " | " << b.rejections.featureless << " | "
       << (b.vs_tracker.n ? num(b.vs_tracker.mean_cm) : std::string("–")) << " |\n";
  }
}

}  // namespace

std::string positionsMarkdown(const ExperimentSpec& spec, const ReportContext& ctx,
                              const PositionSummary& s, const std::vector<ThresholdPoint>& sweep,
                              double threshold) {
  std::ostringstream md;
  header(md, spec, ctx);
  md << s.positions << " random test positions, uniform over the free space of the mapped area"
     << " (within one spacing of a training position, " << num(100 * spec.clearance, 0)
     << " cm from obstacles); ";
  if (spec.evaluated_heading) {
    md << "one view evaluated, looking at " << num(common::rad2deg(*spec.evaluated_heading), 0)
       << "°";
  } else {
    md << "one view per position, in a viewing direction of the map drawn at random";
  }
  md << " (the robot's heading error when it turns: σ = " << num(spec.heading_jitter_deg, 1)
     << "°). Estimates under the likelihood threshold are rejected. The tracker missed "
     << s.no_tracker << " position(s). One-view localization took "
     << num(ctx.median_ms_per_image, 1) << " ms per image (median, wall time).\n\n";

  md << "## Against the tracker's estimate (as the paper)\n\n" << kStatsHeader;
  const PaperFigure* rej = paperFigure(spec, "rejected");
  const std::string paper_n = num(spec.paper_positions - (rej ? rej->value : 0.0), 0);
  md << "| **paper** (vision) | " << paper_n << " | "
     << (rej ? num(rej->value, 0) + " of " + std::to_string(spec.paper_positions)
             : std::string("–"))
     << " | " << paperValue(spec, "mean_cm") << " | " << paperValue(spec, "mean_x_cm") << " | "
     << paperValue(spec, "mean_y_cm") << " | – | " << paperValue(spec, "min_cm", 2) << " | "
     << paperValue(spec, "max_cm") << " | – |\n";
  const std::string rej_one =
      std::to_string(s.rejections.rejected) + " of " + std::to_string(s.positions);
  statsRow(md, "vision, one view", s.vision_vs_tracker, rej_one);
  if (spec.four_views) {
    statsRow(md, "vision, " + fusedViewsLabel(s) + " (beyond the paper)", s.four_view_vs_tracker,
             std::to_string(s.four_view_rejected) + " of " + std::to_string(s.positions));
  }
  directionRows(md, s, false);
  statsRow(md, "baseline: nearest-neighbour image retrieval", s.retrieval_vs_tracker, "–");
  statsRow(md, "baseline: odometry only (tour of the positions)", s.odometry_vs_tracker, "–");

  md << "\nOf the " << s.rejections.rejected << " rejected one-view estimates, "
     << s.rejections.unmapped << " had fewer than " << kMinMapLandmarks
     << " landmarks of the map in view at their true pose (the map has nothing there to localize "
        "them with: blank wall areas, a wall or box too near), and "
     << s.rejections.featureless << " were featureless (under "
     << num(100 * spec.localizer.acceptance.featureless_fraction, 0)
     << " % of the image on an edge: a blank surface that no map and no localizer can place)";
  for (const auto& d : s.by_direction) {
    md << (&d == &s.by_direction.front() ? ". By direction: " : "; ")
       << num(common::rad2deg(d.heading), 0) << "° " << d.rejections.unmapped << " unmapped and "
       << d.rejections.featureless << " featureless of " << d.rejections.rejected;
  }
  md << ".\n";
  facingDistanceTable(md, s);
  if (!sweep.empty()) {
    md << "\n## The likelihood threshold (one view)\n\n"
       << "Rejected estimates and the error of the accepted ones (against the tracker) for other "
          "thresholds on the log-likelihood ratio; the other acceptance tests unchanged. "
       << "Applied: " << num(threshold, 0) << ".\n\n"
       << "| threshold | rejected | mean (cm) | max (cm) |\n|---|---|---|---|\n";
    for (const auto& p : sweep) {
      const int t = static_cast<int>(std::lround(p.threshold));
      if (t % 5 != 0 && std::abs(p.threshold - threshold) > 1e-9) continue;
      md << "| " << num(p.threshold, 0)
         << (std::abs(p.threshold - threshold) < 1e-9 ? " (applied)" : "") << " | " << p.rejected
         << " of " << s.positions << " | " << (p.vs_tracker.n ? num(p.vs_tracker.mean_cm) : "–")
         << " | " << (p.vs_tracker.n ? num(p.vs_tracker.max_cm) : "–") << " |\n";
    }
  }
  md << "\n## Against the truth\n\n" << kStatsHeader;
  statsRow(md, "vision, one view (accepted)", s.vision_vs_truth, rej_one);
  statsRow(md, "vision, one view (all, rejected included)", s.all_vs_truth, "–");
  if (spec.four_views) {
    statsRow(md, "vision, " + fusedViewsLabel(s), s.four_view_vs_truth,
             std::to_string(s.four_view_rejected) + " of " + std::to_string(s.positions));
  }
  directionRows(md, s, true);
  statsRow(md, "baseline: nearest-neighbour image retrieval", s.retrieval_vs_truth, "–");
  statsRow(md, "baseline: odometry only", s.odometry_vs_truth, "–");
  statsRow(md, "the tracker's estimate", s.tracker_vs_truth, "–");
  if (s.one_view_nees.n > 0) {
    const fusion::VisualFixNoise floor;
    md << "\nDo the covariances cover the errors? Over the " << s.one_view_nees.n
       << " accepted one-view fixes (every direction measured), the NEES against the truth (x, y, "
          "heading; a consistent estimator has median 2.37 and 95 % under "
       << num(s.one_view_nees.bound_95, 2) << ") has median " << num(s.one_view_nees.median_nees, 1)
       << ", " << num(100 * s.one_view_nees.share_within_95, 0)
       << " % under the bound, with the localizer's covariance; as the EKF takes a fix (its floor "
          "of "
       << num(100 * floor.position_floor_m, 0) << " cm and "
       << num(common::rad2deg(floor.heading_floor_rad), 0) << "° for the landmark models' error), "
       << "median " << num(s.one_view_fix_nees.median_nees, 2) << ", "
       << num(100 * s.one_view_fix_nees.share_within_95, 0) << " % under it.\n";
  }
  if (!ctx.figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : ctx.figures) md << "- [" << f << "](" << f << ")\n";
  }
  return md.str();
}

std::string walkMarkdown(const ExperimentSpec& spec, const ReportContext& ctx,
                         const WalkResult& walk, const WalkEnd& e) {
  std::ostringstream md;
  header(md, spec, ctx);
  int accepted = 0, used = 0, again = 0;
  for (const auto& s : walk.stops) {
    accepted += s.vision.accepted;
    again += !s.vision.accepted && s.look_again.accepted;
    used += s.fix_used;
  }
  md << walk.planned.size() << " random steps from a random start (" << num(walk.start.x, 2) << ", "
     << num(walk.start.y, 2) << ") m; an image at each of the " << walk.stops.size()
     << " stops after turning to the nearest viewing direction of the map. The odometry estimate "
     << "starts at the tracker's estimate. Vision accepted at " << accepted << " of "
     << walk.stops.size() << " stops; the EKF took " << used << " fixes. Looking again in the "
     << "map's other directions where a view was rejected (beyond the paper; the EKF does not "
     << "take these) placed " << again << " of the " << walk.stops.size() - accepted
     << " others.\n";
  const WalkTally peer = peerTally(walk);
  if (peer.stops > 0) {
    md << "\nThe structure-based peer (features/) localized the same images: accepted at "
       << peer.accepted << " of " << peer.stops
       << " stops; the same EKF, fed by its fixes over the "
       << "same odometry, took " << peer.fixes_used << " (the robot drives on tether's EKF).\n";
  }
  if (!walk.warning.empty()) md << "\n**warning:** " << walk.warning << "\n";
  md << "\n## End of the walk\n\n"
     << "| estimate | paper, vs tracker (cm) | vs tracker (cm) | vs truth (cm) |\n"
     << "|---|---|---|---|\n";
  md << "| odometry only | " << paperValue(spec, "odometry_end_cm") << " | "
     << num(e.odometry_vs_tracker) << " | " << num(e.odometry_vs_truth) << " |\n";
  md << "| vision" << (e.vision_accepted ? "" : " (rejected)") << " | "
     << paperValue(spec, "vision_end_cm") << " | " << num(e.vision_vs_tracker) << " | "
     << num(e.vision_vs_truth) << " |\n";
  md << "| vision, looking again when rejected (" << e.look_again_views << " view"
     << (e.look_again_views > 1 ? "s" : "") << (e.look_again_accepted ? "" : ", rejected")
     << "; beyond the paper) | – | " << num(e.look_again_vs_tracker) << " | "
     << num(e.look_again_vs_truth) << " |\n";
  md << "| vision + odometry (EKF) | – | " << num(e.fused_vs_tracker) << " | "
     << num(e.fused_vs_truth) << " |\n";
  if (e.has_peer) {
    md << "| peer (features), one view" << (e.peer_accepted ? "" : " (rejected)") << " | – | "
       << num(e.peer_vs_tracker) << " | " << num(e.peer_vs_truth) << " |\n";
    md << "| peer (features) + odometry (the same EKF) | – | " << num(e.peer_fused_vs_tracker)
       << " | " << num(e.peer_fused_vs_truth) << " |\n";
  }
  md << "| baseline: nearest-neighbour retrieval | – | " << num(e.retrieval_vs_tracker) << " | "
     << num(e.retrieval_vs_truth) << " |\n";
  md << "| the tracker's estimate | – | – | " << num(e.tracker_vs_truth) << " |\n";

  md << "\n## Every stop (errors against the truth, cm)\n\n"
     << "| stop | truth x, y (m) | odometry | vision | EKF | NN retrieval | tracker |"
     << (e.has_peer ? " peer | peer EKF |" : "") << "\n|---|---|---|---|---|---|---|"
     << (e.has_peer ? "---|---|" : "") << "\n";
  for (size_t i = 0; i < walk.stops.size(); ++i) {
    const auto& s = walk.stops[i];
    md << "| " << i << " | " << num(s.truth.x, 2) << ", " << num(s.truth.y, 2) << " | "
       << num(positionErrorCm(s.odometry, s.truth)) << " | "
       << num(positionErrorCm(s.vision.pose, s.truth)) << (s.vision.accepted ? "" : " (rej.)")
       << " | " << num(positionErrorCm(s.fused, s.truth)) << " | "
       << (s.retrieval.index >= 0 ? num(positionErrorCm(s.retrieval.pose, s.truth)) : "–") << " | "
       << (s.tracker ? num(positionErrorCm(s.tracker->pose, s.truth)) : "–") << " |";
    if (s.peer) {
      md << " " << num(positionErrorCm(s.peer->fix.pose, s.truth))
         << (s.peer->fix.accepted ? "" : " (rej.)") << " | "
         << num(positionErrorCm(s.peer->fused, s.truth)) << " |";
    } else if (e.has_peer) {
      md << " – | – |";
    }
    md << "\n";
  }
  if (!ctx.figures.empty()) {
    md << "\n## Figures\n\n";
    for (const auto& f : ctx.figures) md << "- [" << f << "](" << f << ")\n";
  }
  return md.str();
}

nlohmann::json positionsMetrics(const ExperimentSpec& spec, const PositionSummary& s) {
  auto mean = [](const ErrorStats& e) {
    return e.n ? nlohmann::json(e.mean_cm) : nlohmann::json();
  };
  nlohmann::json m;
  m["positions"] = s.positions;
  m["mean_cm"] = mean(s.vision_vs_tracker);
  m["nn_retrieval_mean_cm"] = mean(s.retrieval_vs_tracker);
  m["odometry_mean_cm"] = mean(s.odometry_vs_tracker);
  m.update(toJson(s.rejections));
  if (s.one_view_nees.n > 0) {
    m["nees"] = {{"median", s.one_view_nees.median_nees},
                 {"within_95", s.one_view_nees.share_within_95},
                 {"fix_median", s.one_view_fix_nees.median_nees},
                 {"fix_within_95", s.one_view_fix_nees.share_within_95}};
  }
  if (spec.kind == ExperimentKind::kExp2 || spec.kind == ExperimentKind::kDemo) {
    m["mean_x_cm"] = s.vision_vs_tracker.mean_x_cm;
    m["mean_y_cm"] = s.vision_vs_tracker.mean_y_cm;
    m["min_cm"] = s.vision_vs_tracker.min_cm;
    m["max_cm"] = s.vision_vs_tracker.max_cm;
  }
  if (spec.four_views) {
    m["four_view_mean_cm"] = mean(s.four_view_vs_tracker);
    m["four_view_rejected"] = s.four_view_rejected;
  }
  if (!s.by_direction.empty()) {
    nlohmann::json d = nlohmann::json::object();
    for (const auto& q : s.by_direction) {
      nlohmann::json& j = d[std::to_string(std::lround(common::rad2deg(q.heading)))];
      j = {{"mean_cm", mean(q.vs_tracker)}, {"views", q.views}};
      j.update(toJson(q.rejections));
    }
    m["one_view_by_direction"] = d;
  }
  if (!s.by_facing_distance.empty())
    m["one_view_by_facing_distance"] = toJson(s.by_facing_distance);
  m["truth"] = {{"mean_cm", mean(s.vision_vs_truth)},
                {"max_cm", s.vision_vs_truth.max_cm},
                {"four_view_mean_cm", mean(s.four_view_vs_truth)},
                {"nn_retrieval_mean_cm", mean(s.retrieval_vs_truth)},
                {"odometry_mean_cm", mean(s.odometry_vs_truth)},
                {"tracker_mean_cm", mean(s.tracker_vs_truth)}};
  return m;
}

nlohmann::json walkMetrics(const WalkEnd& e, const WalkTally& tether, const WalkTally& peer) {
  auto n = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json m = {{"vision_end_cm", n(e.vision_vs_tracker)},
                      {"odometry_end_cm", n(e.odometry_vs_tracker)},
                      {"fused_end_cm", n(e.fused_vs_tracker)},
                      {"nn_retrieval_end_cm", n(e.retrieval_vs_tracker)},
                      {"vision_end_accepted", e.vision_accepted},
                      {"vision_look_again_end_cm", n(e.look_again_vs_tracker)},
                      {"vision_look_again_views", e.look_again_views},
                      {"truth",
                       {{"vision_end_cm", n(e.vision_vs_truth)},
                        {"vision_look_again_end_cm", n(e.look_again_vs_truth)},
                        {"odometry_end_cm", n(e.odometry_vs_truth)},
                        {"fused_end_cm", n(e.fused_vs_truth)},
                        {"nn_retrieval_end_cm", n(e.retrieval_vs_truth)},
                        {"tracker_end_cm", n(e.tracker_vs_truth)}}},
                      {"stops", tether.stops},
                      {"vision_accepted_stops", tether.accepted},
                      {"fixes_used", tether.fixes_used},
                      {"tether_ms_per_image", tether.ms_per_image}};
  if (!e.has_peer || peer.stops == 0) return m;
  m["features_vision_end_cm"] = n(e.peer_vs_tracker);
  m["features_fused_end_cm"] = n(e.peer_fused_vs_tracker);
  m["features_vision_end_accepted"] = e.peer_accepted;
  m["features_accepted_stops"] = peer.accepted;
  m["features_fixes_used"] = peer.fixes_used;
  m["features_ms_per_image"] = peer.ms_per_image;
  m["truth"]["features_vision_end_cm"] = n(e.peer_vs_truth);
  m["truth"]["features_fused_end_cm"] = n(e.peer_fused_vs_truth);
  return m;
}

}  // namespace tether::experiments
