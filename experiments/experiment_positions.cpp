#include "experiments/experiment_positions.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <stdexcept>
#include <string>

#include "common/angle.h"
#include "experiments/experiment_odometry_tour.h"
#include "fusion/visual_fix_noise.h"
#include "planner/random_poses.h"

namespace tether::experiments {

namespace {

double nearestDistance(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p) {
  double best = 1e18;
  for (const auto& q : pts) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

nlohmann::json poseJson(const common::Pose2& p) { return {p.x, p.y, p.theta}; }

// NNN_view_DEG.png: the position's index and the view's nominal world heading (0..359).
void saveView(const std::string& dir, size_t index, double heading, const cv::Mat& image) {
  const int deg =
      static_cast<int>(std::lround(common::rad2deg(common::wrapAngle(heading)) + 360)) % 360;
  char name[64];
  std::snprintf(name, sizeof name, "%03zu_view_%03d.png", index, deg);
  const std::string path = (std::filesystem::path(dir) / name).string();
  if (!cv::imwrite(path, image))
    throw std::runtime_error("cannot write the test view '" + path + "'");
}

}  // namespace

bool TestArea::contains(const Eigen::Vector2d& p) const {
  for (const auto& s : stations) {
    if ((s - p).norm() < min_station_distance) return false;
  }
  return nearestDistance(training_positions, p) <= max_distance;
}

std::vector<Eigen::Vector2d> randomTestPositions(const TestArea& area, int n, double clearance,
                                                 uint32_t seed) {
  if (!area.floor) throw std::invalid_argument("randomTestPositions: no floor map");
  if (area.training_positions.empty()) {
    throw std::runtime_error("randomTestPositions: no training positions (empty map area)");
  }
  std::vector<Eigen::Vector2d> out;
  // Batches of free poses from the planner's sampler, filtered to the mapped area; each batch
  // has its own seed derived from `seed`, so the result depends on the seed only.
  for (uint32_t batch = 0; static_cast<int>(out.size()) < n; ++batch) {
    if (batch > 200) {
      throw std::runtime_error("randomTestPositions: found only " + std::to_string(out.size()) +
                               " of " + std::to_string(n) +
                               " positions in the mapped area (clearance " +
                               std::to_string(clearance) + " m)");
    }
    const auto poses =
        planner::randomFreePoses(*area.floor, std::max(4 * n, 20), clearance, seed + 7919 * batch);
    for (const auto& p : poses) {
      if (static_cast<int>(out.size()) >= n) break;
      if (area.contains(p.translation())) {
        out.push_back(p.translation());
      }
    }
  }
  return out;
}

std::vector<PositionTrial> runPositionTrials(const localization::MapLocalizer& localizer,
                                             const NearestImageRetrieval* retrieval,
                                             const features::FeatureLocalizer* peer,
                                             ExperimentObserver& observer, const TestArea& area,
                                             const ExperimentSpec& spec,
                                             const TrialProgress& progress) {
  const auto& map = localizer.map();
  std::vector<double> headings;  // map groups a view may be evaluated in
  for (const auto& h : map.headings) {
    if (h.landmarks.size() >= 5) headings.push_back(h.reference_theta);
  }
  if (headings.empty())
    throw std::runtime_error(
        "runPositionTrials: no viewing direction of the map has 5 landmarks or more (" +
        std::to_string(map.landmarkCount()) + " landmarks in " +
        std::to_string(map.headings.size()) + " group(s))");
  const auto positions = randomTestPositions(area, spec.positions, spec.clearance, spec.seed);
  std::mt19937_64 rng(spec.seed * 6364136223846793005ULL + 1442695040888963407ULL);
  std::normal_distribution<double> jitter(0.0, common::deg2rad(spec.heading_jitter_deg));
  // Turns between the four views are measured by odometry: small errors only.
  std::normal_distribution<double> turn_error(0.0, common::deg2rad(0.3));
  std::uniform_int_distribution<size_t> pick(0, headings.size() - 1);

  if (!spec.views_dir.empty()) std::filesystem::create_directories(spec.views_dir);
  std::vector<PositionTrial> trials;
  for (size_t i = 0; i < positions.size(); ++i) {
    PositionTrial t;
    t.nominal_heading = spec.evaluated_heading ? *spec.evaluated_heading : headings[pick(rng)];
    const double theta = t.nominal_heading + jitter(rng);
    t.truth = common::Pose2(positions[i].x(), positions[i].y(), theta);
    const int station = observer.stationFor(positions[i]);
    const cv::Mat image = observer.image(t.truth, station);
    if (!spec.views_dir.empty()) saveView(spec.views_dir, i, t.nominal_heading, image);
    t.tracker = observer.trackerFix(t.truth, station);

    localization::LocalizeOptions opt;
    opt.heading_hint = t.nominal_heading;
    const auto t0 = std::chrono::steady_clock::now();
    t.vision = localizer.localize(image, opt);
    t.seconds_vision = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.landmarks_at_truth = localizer.expectedInView(t.truth);
    t.facing_distance_m = facingDistance(observer.world(), t.truth);
    if (retrieval) t.retrieval = retrieval->query(image, t.nominal_heading);
    if (peer) {
      const auto t1 = std::chrono::steady_clock::now();
      // Through the lens the map was learned with, as tether's own localizer sees the view.
      t.peer = peer->localize(localizer.undistorted(image), t.nominal_heading);
      t.seconds_peer = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    }
    if (spec.four_views) {
      std::vector<localization::LocalizationView> views{{image, 0.0}};
      std::vector<common::Pose2> truths{t.truth};
      for (int k = 1; k < 4; ++k) {
        const double off = k * common::kPi / 2;
        // Only directions the map has learned (a view without its group would be matched
        // against another direction's landmarks).
        bool known = false;
        for (const auto& h : map.headings) {
          known =
              known || (!h.landmarks.empty() &&
                        std::abs(common::angleDiff(h.reference_theta, t.nominal_heading + off)) <
                            common::deg2rad(20.0));
        }
        if (!known) continue;
        const common::Pose2 pose(t.truth.x, t.truth.y, theta + off + turn_error(rng));
        views.push_back({observer.image(pose, station), off});
        truths.push_back(pose);
        if (!spec.views_dir.empty())
          saveView(spec.views_dir, i, t.nominal_heading + off, views.back().image);
      }
      t.views_fused = static_cast<int>(views.size());
      t.four_view = localizer.localizeViews(views, opt);
      for (size_t k = 1; k < views.size(); ++k) {
        localization::LocalizeOptions alone;
        alone.heading_hint = common::wrapAngle(t.nominal_heading + views[k].heading_offset);
        t.other_views.push_back({views[k].heading_offset, truths[k],
                                 localizer.localize(views[k].image, alone),
                                 localizer.expectedInView(truths[k])});
      }
    }
    trials.push_back(std::move(t));
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(positions.size()));
  }
  if (!trials.empty()) {
    std::vector<common::Pose2> truth;
    for (const auto& t : trials) truth.push_back(t.truth);
    const auto& first = trials.front().tracker.explorer;
    const auto odo = odometryTour(truth, first ? first->pose : truth.front(),
                                  observer.world().explorer, spec.seed + 17);
    for (size_t i = 0; i < trials.size(); ++i) trials[i].odometry = odo[i];
  }
  return trials;
}

namespace {

// Estimates beside the poses they are compared with, for errorStats.
struct PosePairs {
  std::vector<common::Pose2> estimates, references;
  void add(const common::Pose2& estimate, const common::Pose2& reference) {
    estimates.push_back(estimate);
    references.push_back(reference);
  }
  ErrorStats stats() const { return errorStats(estimates, references); }
};

// One viewing direction alone (view 0's first), keyed by its nominal heading in degrees.
struct DirectionTally {
  long key = 0;  // degrees
  double heading = 0.0;
  int views = 0;
  Rejections rejections;
  PosePairs vs_tracker, vs_truth;
};

// Counts one view of a trial into the tally of its direction (`heading`, nominal).
void tallyView(double heading, const common::Pose2& truth,
               const localization::LocalizationResult& r, int at_truth, const PositionTrial& t,
               std::vector<DirectionTally>* dirs) {
  const long key = std::lround(common::rad2deg(common::wrapAngle(heading)));
  auto d = std::find_if(dirs->begin(), dirs->end(),
                        [&](const DirectionTally& q) { return q.key == key; });
  if (d == dirs->end()) {
    dirs->push_back({});
    d = dirs->end() - 1;
    d->key = key;
    d->heading = common::wrapAngle(heading);
  }
  ++d->views;
  d->rejections.count(r, at_truth);
  if (!r.accepted) return;
  d->vs_truth.add(r.pose, truth);
  if (t.tracker.explorer) {
    // The tracker measured view 0's pose; the robot turned by the nominal offset since.
    const common::Pose2& tracked = t.tracker.explorer->pose;
    d->vs_tracker.add(r.pose,
                      common::Pose2(tracked.x, tracked.y,
                                    tracked.theta + common::angleDiff(heading, t.nominal_heading)));
  }
}

// The single views of the trials that looked in several directions, by direction.
std::vector<DirectionSummary> summarizeDirections(const std::vector<PositionTrial>& trials) {
  std::vector<DirectionTally> dirs;
  for (const auto& t : trials) {
    if (t.other_views.empty()) continue;
    tallyView(t.nominal_heading, t.truth, t.vision, t.landmarks_at_truth, t, &dirs);
    for (const auto& v : t.other_views)
      tallyView(t.nominal_heading + v.offset, v.truth, v.result, v.landmarks_at_truth, t, &dirs);
  }
  std::vector<DirectionSummary> out;
  for (const auto& d : dirs) {
    DirectionSummary ds;
    ds.heading = d.heading;
    ds.views = d.views;
    ds.rejections = d.rejections;
    ds.vs_tracker = d.vs_tracker.stats();
    ds.vs_truth = d.vs_truth.stats();
    out.push_back(ds);
  }
  return out;
}

// NEES of every accepted single view against the truth: with the localizer's own covariance
// and with the floored one the filter takes.
void summarizeConsistency(const std::vector<PositionTrial>& trials, PositionSummary* s) {
  std::vector<common::Pose2> e, r;
  std::vector<Eigen::Matrix3d> raw, floored;
  auto take = [&](const localization::LocalizationResult& v, const common::Pose2& truth) {
    if (!v.accepted) return;
    e.push_back(v.pose);
    r.push_back(truth);
    raw.push_back(v.covariance);
    floored.push_back(fusion::visualFixObservation(v.pose, v.covariance).cov);
  };
  for (const auto& t : trials) {
    take(t.vision, t.truth);
    for (const auto& v : t.other_views) take(v.result, v.truth);
  }
  s->one_view_nees = consistencyStats(e, raw, r);
  s->one_view_fix_nees = consistencyStats(e, floored, r);
}

}  // namespace

PositionSummary summarizeTrials(const std::vector<PositionTrial>& trials) {
  PositionSummary s;
  s.positions = static_cast<int>(trials.size());
  PosePairs vision_tracker, vision_truth, all_truth, four_tracker, four_truth, retrieval_tracker,
      retrieval_truth, tracker_truth, odometry_tracker, odometry_truth;
  for (const auto& t : trials) {
    const bool tracked = t.tracker.explorer.has_value();
    if (!tracked) ++s.no_tracker;
    odometry_truth.add(t.odometry, t.truth);
    if (tracked) {
      tracker_truth.add(t.tracker.explorer->pose, t.truth);
      odometry_tracker.add(t.odometry, t.tracker.explorer->pose);
    }
    all_truth.add(t.vision.pose, t.truth);
    if (t.vision.accepted) {
      vision_truth.add(t.vision.pose, t.truth);
      if (tracked) vision_tracker.add(t.vision.pose, t.tracker.explorer->pose);
    }
    s.rejections.count(t.vision, t.landmarks_at_truth);
    if (t.four_view) {
      s.mean_views_fused += static_cast<double>(t.views_fused) / trials.size();
      if (t.four_view->accepted) {
        four_truth.add(t.four_view->pose, t.truth);
        if (tracked) four_tracker.add(t.four_view->pose, t.tracker.explorer->pose);
      } else {
        ++s.four_view_rejected;
      }
    }
    if (t.retrieval.index >= 0) {
      retrieval_truth.add(t.retrieval.pose, t.truth);
      if (tracked) retrieval_tracker.add(t.retrieval.pose, t.tracker.explorer->pose);
    }
  }
  s.by_direction = summarizeDirections(trials);
  summarizeConsistency(trials, &s);
  s.by_facing_distance = byFacingDistance(trials, facingDistanceEdges());
  s.vision_vs_tracker = vision_tracker.stats();
  s.vision_vs_truth = vision_truth.stats();
  s.all_vs_truth = all_truth.stats();
  s.four_view_vs_tracker = four_tracker.stats();
  s.four_view_vs_truth = four_truth.stats();
  s.retrieval_vs_tracker = retrieval_tracker.stats();
  s.retrieval_vs_truth = retrieval_truth.stats();
  s.tracker_vs_truth = tracker_truth.stats();
  s.odometry_vs_tracker = odometry_tracker.stats();
  s.odometry_vs_truth = odometry_truth.stats();
  return s;
}

nlohmann::json toJson(const PositionSummary& s) {
  nlohmann::json dirs = nlohmann::json::array();
  for (const auto& d : s.by_direction) {
    nlohmann::json j = {{"heading", d.heading},
                        {"views", d.views},
                        {"vs_tracker", toJson(d.vs_tracker)},
                        {"vs_truth", toJson(d.vs_truth)}};
    j.update(toJson(d.rejections));
    dirs.push_back(j);
  }
  nlohmann::json j = {{"positions", s.positions},
                      {"one_view_by_direction", dirs},
                      {"one_view_by_facing_distance", toJson(s.by_facing_distance)},
                      {"one_view_nees", toJson(s.one_view_nees)},
                      {"one_view_fix_nees", toJson(s.one_view_fix_nees)},
                      {"no_tracker", s.no_tracker},
                      {"vision_vs_tracker", toJson(s.vision_vs_tracker)},
                      {"vision_vs_truth", toJson(s.vision_vs_truth)},
                      {"all_estimates_vs_truth", toJson(s.all_vs_truth)},
                      {"four_view_vs_tracker", toJson(s.four_view_vs_tracker)},
                      {"four_view_vs_truth", toJson(s.four_view_vs_truth)},
                      {"four_view_rejected", s.four_view_rejected},
                      {"mean_views_fused", s.mean_views_fused},
                      {"nn_retrieval_vs_tracker", toJson(s.retrieval_vs_tracker)},
                      {"nn_retrieval_vs_truth", toJson(s.retrieval_vs_truth)},
                      {"odometry_vs_tracker", toJson(s.odometry_vs_tracker)},
                      {"odometry_vs_truth", toJson(s.odometry_vs_truth)},
                      {"tracker_vs_truth", toJson(s.tracker_vs_truth)}};
  j.update(toJson(s.rejections));
  return j;
}

nlohmann::json trialsJson(const std::vector<PositionTrial>& trials) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& t : trials) {
    nlohmann::json j;
    j["truth"] = poseJson(t.truth);
    j["nominal_heading"] = t.nominal_heading;
    j["station"] = t.tracker.station;
    if (t.tracker.explorer) {
      j["tracker"] = poseJson(t.tracker.explorer->pose);
    } else {
      j["tracker"] = nullptr;
      j["tracker_reason"] = t.tracker.reason;
    }
    auto loc = [](const localization::LocalizationResult& r) {
      return nlohmann::json{
          {"pose", poseJson(r.pose)},
          {"accepted", r.accepted},
          {"reason", r.reason},
          {"passes_except_ratio", r.passes_except_ratio},
          {"textured_fraction", r.textured_fraction},
          {"featureless", r.featureless},
          {"log_likelihood", r.log_likelihood},
          {"log_likelihood_ratio", r.log_likelihood_ratio},
          {"landmarks_matched", r.landmarks_matched},
          {"inliers", r.inliers},
          {"landmarks_in_view", r.landmarks_in_view},
          {"landmarks_found", r.landmarks_found},
          {"rival_log_likelihood_ratio", std::isfinite(r.rival_log_likelihood_ratio)
                                             ? nlohmann::json(r.rival_log_likelihood_ratio)
                                             : nlohmann::json()},
          {"hypotheses", r.hypotheses},
          {"sigma_xy_cm",
           100.0 * std::sqrt(std::max(0.0, r.covariance(0, 0) + r.covariance(1, 1)))}};
    };
    j["odometry"] = poseJson(t.odometry);
    j["vision"] = loc(t.vision);
    j["vision"]["ms"] = 1000.0 * t.seconds_vision;
    j["vision"]["landmarks_at_truth"] = t.landmarks_at_truth;
    j["vision"]["facing_distance_m"] =
        std::isfinite(t.facing_distance_m) ? nlohmann::json(t.facing_distance_m) : nlohmann::json();
    if (t.four_view) {
      j["four_view"] = loc(*t.four_view);
      j["four_view"]["views"] = t.views_fused;
      nlohmann::json others = nlohmann::json::array();
      for (const auto& v : t.other_views) {
        nlohmann::json o = loc(v.result);
        o["offset"] = v.offset;
        o["truth"] = poseJson(v.truth);
        o["landmarks_at_truth"] = v.landmarks_at_truth;
        others.push_back(o);
      }
      j["other_views"] = others;
    }
    if (t.peer) {
      j["features"] = {{"pose", poseJson(t.peer->pose)}, {"accepted", t.peer->accepted},
                       {"reason", t.peer->reason},       {"matches", t.peer->matches},
                       {"inliers", t.peer->inliers},     {"rms_px", t.peer->rms_px},
                       {"ms", 1000.0 * t.seconds_peer}};
    }
    if (t.retrieval.index >= 0) {
      j["nn_retrieval"] = {{"pose", poseJson(t.retrieval.pose)},
                           {"correlation", t.retrieval.correlation},
                           {"index", t.retrieval.index}};
    }
    a.push_back(j);
  }
  return a;
}

}  // namespace tether::experiments
