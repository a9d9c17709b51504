#include "localization/map_localizer.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "common/angle.h"
#include "common/heap_retention.h"
#include "localization/image_texture.h"
#include "localization/localizer_acceptance.h"
#include "localization/localizer_candidates.h"
#include "localization/localizer_optimiser.h"
#include "localization/localizer_refiners.h"
#include "localization/localizer_verification.h"

namespace tether::localization {
namespace {

// A share as a percentage for messages: "1.3 %".
std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * share);
  return text;
}

}  // namespace

MapLocalizer::MapLocalizer(landmarks::LandmarkMap map, const LocalizerParams& params)
    : map_(std::move(map)), params_(params) {
  common::retainFreedHeap();  // each image's buffers are reused, not faulted in again
  params_.validate();
  if (!map_.camera.valid()) {
    throw std::invalid_argument(
        "MapLocalizer: the map's camera is not valid (" + std::to_string(map_.camera.width) + "x" +
        std::to_string(map_.camera.height) + ", fx " + std::to_string(map_.camera.fx) + ")");
  }
  if (map_.landmarkCount() == 0) {
    throw std::invalid_argument("MapLocalizer: the map holds no landmarks");
  }
  if (map_.calibration) {
    undistort_ = common::Undistorter(
        *map_.calibration, {map_.camera.fx, map_.camera.fy, map_.camera.cx, map_.camera.cy});
  }
  grid_ = SearchGrid::over(map_, params_);
  groups_.reserve(map_.headings.size());
  for (const auto& h : map_.headings)
    groups_.push_back(LocalizerGroup::build(h, map_, params_, grid_));
}

ViewAttitudePrior MapLocalizer::attitudePrior() const {
  ViewAttitudePrior a;
  a.tilt_sigma_px = map_.camera.fy * std::tan(common::deg2rad(params_.likelihood.tilt_sigma_deg));
  a.roll_sigma_rad = common::deg2rad(params_.likelihood.roll_sigma_deg);
  a.cx = map_.camera.cx;
  a.cy = map_.camera.cy;
  return a;
}

int MapLocalizer::expectedInView(const common::Pose2& pose) const {
  const landmarks::HeadingMap* hm = map_.nearestHeading(pose.theta);
  if (!hm) return 0;
  const size_t g = static_cast<size_t>(hm - map_.headings.data());
  const LocalizerGroup& grp = groups_[g];
  std::vector<double> seen;
  grp.seenFractions(pose.x, pose.y, &seen);
  int n = 0;
  for (size_t l = 0; l < hm->landmarks.size(); ++l) {
    if (params_.verification.guided_detection * seen[l] <=
        params_.verification.guided_false_detection)
      continue;
    n += grp.predictInImage(l, pose.x, pose.y, pose.theta, map_.camera, map_.tracking.patch_half)
             .has_value();
  }
  return n;
}

void MapLocalizer::checkImage(const cv::Mat& image, const std::string& what) const {
  if (image.empty()) throw LocalizerInputError(what + ": empty image");
  if (image.type() != CV_8UC1) {
    throw LocalizerInputError(what + ": expected an 8-bit grey image, got OpenCV type " +
                              std::to_string(image.type()) + " with " +
                              std::to_string(image.channels()) + " channel(s)");
  }
  if (image.cols != map_.camera.width || image.rows != map_.camera.height) {
    throw LocalizerInputError(what + ": size " + std::to_string(image.cols) + "x" +
                              std::to_string(image.rows) + " does not match the map's camera " +
                              std::to_string(map_.camera.width) + "x" +
                              std::to_string(map_.camera.height));
  }
}

void MapLocalizer::checkOptions(const LocalizeOptions& o) const {
  if (o.heading_hint && !std::isfinite(*o.heading_hint)) {
    throw LocalizerInputError("heading hint " + std::to_string(*o.heading_hint) +
                              ": expected a finite angle (rad)");
  }
  if (o.prior) {
    if (!o.prior->mean.allFinite() || !o.prior->information.allFinite()) {
      throw LocalizerInputError("prior: mean and information must be finite");
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(o.prior->information);
    if (es.eigenvalues().minCoeff() < 0.0) {
      throw LocalizerInputError("prior: information matrix is not positive semi-definite");
    }
  }
  if (o.start && !o.start->vector().allFinite()) {
    throw LocalizerInputError("start pose: x, y and theta must be finite");
  }
}

std::vector<HeadingHypothesis> MapLocalizer::hypotheses(const std::vector<double>& offsets,
                                                        const LocalizeOptions& o) const {
  std::vector<HeadingHypothesis> hyps;
  auto indexOf = [&](const landmarks::HeadingMap* h) {
    return static_cast<int>(h - map_.headings.data());
  };
  std::optional<double> centre = o.heading_hint;
  // A prior as wide as a quarter turn says nothing about the viewing direction.
  if (!centre && o.prior && o.prior->information(2, 2) > 1.0 / (0.5 * 0.5)) {
    centre = o.prior->mean(2);
  }
  std::vector<int> g0s;
  if (centre) {
    g0s.push_back(indexOf(map_.nearestHeading(*centre)));
  } else {
    for (size_t g = 0; g < map_.headings.size(); ++g)
      if (!map_.headings[g].landmarks.empty()) g0s.push_back(static_cast<int>(g));
  }
  for (int g0 : g0s) {
    HeadingHypothesis h;
    h.g0 = g0;
    h.theta_center = centre ? common::wrapAngle(*centre) : map_.headings[g0].reference_theta;
    for (double off : offsets)
      h.view_group.push_back(indexOf(map_.nearestHeading(h.theta_center + off)));
    hyps.push_back(h);
  }
  return hyps;
}

std::vector<LandmarkMatch> MapLocalizer::matchImage(const cv::Mat& image, int heading_index) const {
  checkImage(image);
  const PreparedImage im =
      LandmarkMatcher::prepare(undistort_(image), map_.attention, params_.matcher);
  return groups_.at(heading_index).matcher.match(im);
}

LocalizationResult MapLocalizer::localize(const cv::Mat& image,
                                          const LocalizeOptions& options) const {
  return localizeViews({LocalizationView{image, 0.0}}, options);
}

LocalizationResult MapLocalizer::localizeViews(const std::vector<LocalizationView>& views,
                                               const LocalizeOptions& options) const {
  if (views.empty()) throw LocalizerInputError("localizeViews: no views");
  checkOptions(options);
  std::vector<double> offsets;
  for (size_t k = 0; k < views.size(); ++k) {
    checkImage(views[k].image, "view " + std::to_string(k));
    if (!std::isfinite(views[k].heading_offset)) {
      throw LocalizerInputError("view " + std::to_string(k) + ": heading offset is not finite");
    }
    offsets.push_back(views[k].heading_offset);
  }
  const auto hyps = hypotheses(offsets, options);
  std::vector<std::vector<std::vector<LandmarkMatch>>> matches(
      views.size(), std::vector<std::vector<LandmarkMatch>>(groups_.size()));
  std::vector<PreparedImage> prepared;
  std::vector<std::vector<char>> searched(views.size(), std::vector<char>(groups_.size(), 0));
  int candidates = 0;
  double textured = 0.0;
  for (size_t k = 0; k < views.size(); ++k) {
    prepared.push_back(
        LandmarkMatcher::prepare(undistort_(views[k].image), map_.attention, params_.matcher));
    const PreparedImage& im = prepared.back();
    candidates += static_cast<int>(im.candidates.size());
    textured =
        std::max(textured, texturedFraction(im.edges, params_.acceptance.texture_min_gradient));
    for (const auto& h : hyps) {
      const int g = h.view_group[k];
      if (searched[k][g]) continue;
      searched[k][g] = 1;
      matches[k][g] = groups_[g].matcher.match(im);
    }
  }
  std::vector<const PreparedImage*> images;
  for (const auto& im : prepared) images.push_back(&im);
  LocalizationResult r = solve(offsets, hyps, matches, images, options);
  // A periodic texture leaves few unambiguous matches (every tile's landmark matches as well),
  // and so no start near the right pose, though the guided search finds the view's landmarks
  // there. A rejected view is tried again with each candidate's best landmark, ambiguous or
  // not, as starts; the guided verification and every acceptance test judge the poses so found.
  // Only views whose best pose had too few inliers (found next to nothing): the try costs
  // another solve, and a pose that did find its landmarks was not for want of a start.
  if (!r.accepted && r.inliers < params_.acceptance.min_inliers &&
      params_.verification.guided_matching && params_.verification.retry_ambiguous) {
    bool added = false;
    for (size_t k = 0; k < views.size(); ++k) {
      for (size_t g = 0; g < groups_.size(); ++g) {
        if (!searched[k][g]) continue;
        auto all = groups_[g].matcher.match(prepared[k], 0.0);
        added = added || all.size() > matches[k][g].size();
        matches[k][g] = std::move(all);
      }
    }
    if (added) {
      LocalizationResult again = solve(offsets, hyps, matches, images, options);
      if (again.accepted) r = std::move(again);
    }
  }
  r.candidates = candidates;
  r.textured_fraction = textured;
  r.featureless = textured < params_.acceptance.featureless_fraction;
  if (!r.accepted && r.featureless) {
    r.reason = std::string(views.size() > 1 ? "featureless views" : "featureless view") + " (" +
               percent(textured) + " of the pixels on an edge, under " +
               percent(params_.acceptance.featureless_fraction) + "): " + r.reason;
  }
  return r;
}

LocalizationResult MapLocalizer::localizeMatches(const std::vector<ViewMatches>& views,
                                                 const LocalizeOptions& options) const {
  if (views.empty()) throw LocalizerInputError("localizeMatches: no views");
  checkOptions(options);
  HeadingHypothesis h;
  std::vector<double> offsets;
  std::vector<std::vector<std::vector<LandmarkMatch>>> matches(
      views.size(), std::vector<std::vector<LandmarkMatch>>(groups_.size()));
  for (size_t k = 0; k < views.size(); ++k) {
    const int g = views[k].heading_index;
    if (g < 0 || g >= static_cast<int>(groups_.size())) {
      throw LocalizerInputError("view " + std::to_string(k) + ": heading index " +
                                std::to_string(g) + " not in the map (" +
                                std::to_string(groups_.size()) + " headings)");
    }
    for (const auto& m : views[k].matches) {
      if (m.landmark < 0 || m.landmark >= groups_[g].matcher.landmarkCount() || !m.uv.allFinite()) {
        throw LocalizerInputError("view " + std::to_string(k) + ": match of landmark " +
                                  std::to_string(m.landmark) + " is not in heading " +
                                  std::to_string(g) + " or not finite");
      }
    }
    offsets.push_back(views[k].heading_offset);
    h.view_group.push_back(g);
    matches[k][g] = views[k].matches;
  }
  h.g0 = views[0].heading_index;
  h.theta_center = options.heading_hint ? common::wrapAngle(*options.heading_hint)
                                        : map_.headings[h.g0].reference_theta;
  return solve(offsets, {h}, matches, {}, options);
}

LocalizationResult MapLocalizer::solve(
    const std::vector<double>& offsets, const std::vector<HeadingHypothesis>& hyps,
    const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
    const std::vector<const PreparedImage*>& images, const LocalizeOptions& o) const {
  const SearchContext ctx(map_, params_, groups_, grid_, offsets, hyps, matches, images, o,
                          attitudePrior());
  const auto rejected = [&](const char* reason) {
    return rejectedResult(map_, params_, grid_, hyps, o, reason);
  };
  // A start pose is verified by guided matching even when nothing matched bottom-up.
  if (!ctx.anyMatch() && !ctx.from_start) return rejected("no landmark matched");
  const std::vector<GridStart> starts = gridStarts(ctx);
  const std::vector<Optimum> optima = optimiseStarts(ctx, starts);
  if (optima.empty() && !ctx.from_start) return rejected("no landmark matched");
  SearchState state;
  state.starts = static_cast<int>(starts.size());
  verifyOptima(ctx, optima, &state);
  for (const auto& refiner : defaultRefiners()) refiner->refine(ctx, &state);
  if (state.best.h < 0) return rejected("no landmark matched");
  return acceptBest(ctx, std::move(state));
}

}  // namespace tether::localization
