#include "localization/map_localizer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include "common/angle.h"
#include "localization/image_texture.h"
#include "landmarks/map_area.h"

namespace tether::landmarks {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A share as a percentage for messages: "1.3 %".
std::string percent(double share) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %%", 100.0 * share);
  return text;
}

// Median nearest-neighbour spacing of the training poses of a group, from the landmark whose
// model has the most centres (the centres are the training poses that saw it).
double trainingSpacing(const HeadingMap& g) {
  const LandmarkModel* most = nullptr;
  for (const auto& lm : g.landmarks)
    if (!most || lm.rbf.size() > most->rbf.size()) most = &lm;
  if (!most) return 0.0;
  const Eigen::MatrixXd& c = most->rbf.centres();
  std::vector<Eigen::Vector2d> poses;
  for (Eigen::Index i = 0; i < c.rows(); ++i) poses.emplace_back(c(i, 0), c(i, 1));
  return medianSpacing(poses);
}

int nearestTemplateIndex(const LandmarkModel& lm, double x, double y) {
  int best = 0;
  double bd = kInf;
  for (size_t i = 0; i < lm.templates.size(); ++i) {
    const double d = std::hypot(lm.templates[i].x - x, lm.templates[i].y - y);
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// The optimiser's objective: minus the log posterior, remembering the best point seen (NLopt
// may stop with a round-off error after progress has been made).
struct Objective {
  const PosePosterior* posterior = nullptr;
  double extra_sigma = 0.0;
  double best = kInf;
  Eigen::Vector3d best_x = Eigen::Vector3d::Zero();
  int evaluations = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* o = static_cast<Objective*>(data);
  (void)n;
  const Eigen::Vector3d p(x[0], x[1], x[2]);
  Eigen::Vector3d g;
  const double f = -o->posterior->logPosterior(p, grad ? &g : nullptr, o->extra_sigma);
  ++o->evaluations;
  if (grad) {
    for (int i = 0; i < 3; ++i) grad[i] = -g(i);
  }
  if (f < o->best) {
    o->best = f;
    o->best_x = p;
  }
  return f;
}

// Maximizes the posterior from x within [lo, hi]; returns the best point.
Eigen::Vector3d optimise(const PosePosterior& post, const Eigen::Vector3d& x,
                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                         double extra_sigma, int max_evals) {
  Objective o;
  o.posterior = &post;
  o.extra_sigma = extra_sigma;
  nlopt::opt opt(nlopt::LD_LBFGS, 3);
  opt.set_lower_bounds(std::vector<double>{lo(0), lo(1), lo(2)});
  opt.set_upper_bounds(std::vector<double>{hi(0), hi(1), hi(2)});
  opt.set_min_objective(objective, &o);
  opt.set_xtol_abs(std::vector<double>{1e-5, 1e-5, 1e-6});
  opt.set_ftol_abs(1e-4);  // nats: far below what separates two poses
  opt.set_maxeval(max_evals);
  std::vector<double> v{std::clamp(x(0), lo(0), hi(0)), std::clamp(x(1), lo(1), hi(1)),
                        std::clamp(x(2), lo(2), hi(2))};
  double f = 0.0;
  try {
    opt.optimize(v, f);
  } catch (const std::exception&) {
    // Round-off or a failed line search: the best point seen so far stands.
  }
  if (o.evaluations == 0) return x;
  return o.best_x;
}

}  // namespace

MapLocalizer::MapLocalizer(LandmarkMap map, const LocalizerParams& params)
    : map_(std::move(map)), params_(params) {
  params_.validate();
  if (!map_.camera.valid()) {
    throw std::invalid_argument("MapLocalizer: the map's camera is not valid (" +
                                std::to_string(map_.camera.width) + "x" +
                                std::to_string(map_.camera.height) + ", fx " +
                                std::to_string(map_.camera.fx) + ")");
  }
  if (map_.landmarkCount() == 0) {
    throw std::invalid_argument("MapLocalizer: the map holds no landmarks");
  }
  if (map_.calibration) {
    undistort_ = common::Undistorter(
        *map_.calibration, {map_.camera.fx, map_.camera.fy, map_.camera.cx, map_.camera.cy});
  }
  // One grid over every group's bounds: the views of a multi-view fix share (x, y).
  double xa = kInf, xb = -kInf, ya = kInf, yb = -kInf;
  for (const auto& h : map_.headings) {
    if (h.landmarks.empty()) continue;
    xa = std::min(xa, h.bounds.x_min);
    xb = std::max(xb, h.bounds.x_max);
    ya = std::min(ya, h.bounds.y_min);
    yb = std::max(yb, h.bounds.y_max);
  }
  const double m = params_.bounds_margin_m;
  xa -= m, xb += m, ya -= m, yb += m;
  step_ = params_.grid_spacing_m > 0.0
              ? params_.grid_spacing_m
              : std::max(params_.grid_min_spacing_m,
                         std::sqrt((xb - xa) * (yb - ya) / params_.grid_cells));
  nx_ = std::max(1, static_cast<int>(std::floor((xb - xa) / step_)) + 1);
  ny_ = std::max(1, static_cast<int>(std::floor((yb - ya) / step_)) + 1);
  // Centre the grid on the bounds.
  x0_ = 0.5 * (xa + xb) - 0.5 * step_ * (nx_ - 1);
  y0_ = 0.5 * (ya + yb) - 0.5 * step_ * (ny_ - 1);
  const int cells = nx_ * ny_;

  groups_.reserve(map_.headings.size());
  for (const auto& h : map_.headings) {
    Group g{LandmarkMatcher(h, map_.tracking.patch_half, params_.matcher), {}, {}, {}, 0.3, {}, {},
            {}, {}, {}};
    for (const auto& lm : h.landmarks) {
      g.predictors.emplace_back(lm);
      // The guided search covers the model's own spread: 2.5 sigma of its larger axis.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(lm.cv_covariance);
      const double sd = std::sqrt(std::max(0.0, es.eigenvalues()(1)) +
                                  params_.min_sigma_px * params_.min_sigma_px);
      g.radius.push_back(std::clamp(static_cast<int>(std::ceil(2.5 * sd)),
                                    params_.guided_radius_px, params_.guided_max_radius_px));
    }
    if (params_.twin_min_votes > 0) {
      TwinParams tp;
      tp.min_correlation = params_.twin_min_correlation;
      tp.min_shift_m = params_.ambiguity_distance_m;
      g.twins = findTwins(h, g.predictors, tp);
    }
    if (params_.support_radius_m > 0.0) {
      g.support = params_.support_radius_m;
    } else {
      const double s = trainingSpacing(h);
      g.support = s > 0.0 ? 1.5 * s : 0.3;
    }
    const int nl = static_cast<int>(h.landmarks.size());
    std::vector<std::vector<int>> saw(nl);  // pose indices per landmark
    for (int l = 0; l < nl; ++l) {
      const Eigen::MatrixXd& c = h.landmarks[l].rbf.centres();
      for (Eigen::Index r = 0; r < c.rows(); ++r) {
        const Eigen::Vector2d q(c(r, 0), c(r, 1));
        int at = -1;
        for (size_t i = 0; i < g.poses.size() && at < 0; ++i)
          if ((g.poses[i] - q).norm() < 1e-6) at = static_cast<int>(i);
        if (at < 0) {
          at = static_cast<int>(g.poses.size());
          g.poses.push_back(q);
        }
        saw[l].push_back(at);
      }
    }
    g.seen.assign(static_cast<size_t>(nl) * g.poses.size(), 0);
    for (int l = 0; l < nl; ++l)
      for (int i : saw[l]) g.seen[static_cast<size_t>(l) * g.poses.size() + i] = 1;
    g.u.resize(static_cast<size_t>(nl) * cells);
    g.v.resize(g.u.size());
    g.logv.resize(g.u.size());
#pragma omp parallel for schedule(dynamic)
    for (int l = 0; l < nl; ++l) {
      for (int c = 0; c < cells; ++c) {
        const double x = x0_ + step_ * (c % nx_), y = y0_ + step_ * (c / nx_);
        std::pair<double, size_t> nearest;
        const Eigen::Vector2d uv = g.predictors[l].predictAtReference(x, y, nullptr, &nearest);
        const double d = std::sqrt(nearest.first);
        const double t = d > g.support ? (d - g.support) / g.support : 0.0;
        const size_t k = static_cast<size_t>(l) * cells + c;
        g.u[k] = static_cast<float>(uv.x());
        g.v[k] = static_cast<float>(uv.y());
        g.logv[k] = static_cast<float>(-0.5 * t * t);
      }
    }
    groups_.push_back(std::move(g));
  }
}

void MapLocalizer::Group::seenFractions(double x, double y, std::vector<double>* out) const {
  const size_t np = poses.size(), nl = predictors.size();
  out->assign(nl, 0.0);
  std::vector<size_t> near;
  for (size_t i = 0; i < np; ++i)
    if ((poses[i] - Eigen::Vector2d(x, y)).norm() <= support) near.push_back(i);
  if (near.empty()) return;
  for (size_t l = 0; l < nl; ++l) {
    int n = 0;
    for (size_t i : near) n += seen[l * np + i];
    (*out)[l] = static_cast<double>(n) / near.size();
  }
}

std::optional<Eigen::Vector2d> MapLocalizer::Group::predictInImage(size_t l, double x, double y,
                                                                   double theta,
                                                                   const CameraInfo& cam,
                                                                   int patch_half) const {
  if (!predictors[l].nearSupport(x, y, support)) return std::nullopt;
  Eigen::Vector2d uv;
  double dist = 0.0;
  if (!predictors[l].predict(x, y, theta, &uv, nullptr, &dist)) return std::nullopt;
  const int ph = patch_half;
  if (uv.x() < ph + 1 || uv.y() < ph + 1 || uv.x() > cam.width - ph - 2 ||
      uv.y() > cam.height - ph - 2 || dist > support)
    return std::nullopt;
  return uv;
}

ViewAttitudePrior MapLocalizer::attitudePrior() const {
  ViewAttitudePrior a;
  a.tilt_sigma_px = map_.camera.fy * std::tan(common::deg2rad(params_.tilt_sigma_deg));
  a.roll_sigma_rad = common::deg2rad(params_.roll_sigma_deg);
  a.cx = map_.camera.cx;
  a.cy = map_.camera.cy;
  return a;
}

int MapLocalizer::expectedInView(const common::Pose2& pose) const {
  const HeadingMap* hm = map_.nearestHeading(pose.theta);
  if (!hm) return 0;
  const size_t g = static_cast<size_t>(hm - map_.headings.data());
  const Group& grp = groups_[g];
  std::vector<double> seen;
  grp.seenFractions(pose.x, pose.y, &seen);
  int n = 0;
  for (size_t l = 0; l < hm->landmarks.size(); ++l) {
    if (params_.guided_detection * seen[l] <= params_.guided_false_detection) continue;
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

std::vector<MapLocalizer::Hypothesis> MapLocalizer::hypotheses(
    const std::vector<double>& offsets, const LocalizeOptions& o) const {
  std::vector<Hypothesis> hyps;
  auto indexOf = [&](const HeadingMap* h) { return static_cast<int>(h - map_.headings.data()); };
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
    Hypothesis h;
    h.g0 = g0;
    h.theta_center = centre ? common::wrapAngle(*centre) : map_.headings[g0].reference_theta;
    for (double off : offsets)
      h.view_group.push_back(indexOf(map_.nearestHeading(h.theta_center + off)));
    hyps.push_back(h);
  }
  return hyps;
}

LocalizationResult MapLocalizer::rejected(const std::vector<Hypothesis>& hyps,
                                          const LocalizeOptions& o,
                                          const std::string& reason) const {
  LocalizationResult r;
  r.accepted = false;
  r.reason = reason;
  const HeadingMap* h = hyps.empty() ? nullptr : &map_.headings[hyps[0].g0];
  const double xa = x0_, xb = x0_ + step_ * (nx_ - 1), ya = y0_, yb = y0_ + step_ * (ny_ - 1);
  if (o.prior) {
    r.pose = common::Pose2::fromVector(o.prior->mean);
    Eigen::FullPivLU<Eigen::Matrix3d> lu(o.prior->information);
    if (lu.isInvertible()) {
      r.covariance = lu.inverse();
      return r;
    }
  } else {
    r.pose = common::Pose2(0.5 * (xa + xb), 0.5 * (ya + yb),
                           o.heading_hint ? *o.heading_hint : (h ? h->reference_theta : 0.0));
  }
  // Uniform over the bounds and the heading search (variance of a uniform: width^2 / 12).
  r.covariance.setZero();
  r.covariance(0, 0) = (xb - xa) * (xb - xa) / 12.0;
  r.covariance(1, 1) = (yb - ya) * (yb - ya) / 12.0;
  const double w = 2.0 * common::deg2rad(params_.heading_search_deg);
  r.covariance(2, 2) = hyps.size() > 1 ? common::kPi * common::kPi / 3.0 : w * w / 12.0;
  r.heading_id = h ? h->heading_id : -1;
  return r;
}

std::vector<LandmarkMatch> MapLocalizer::matchImage(const cv::Mat& image,
                                                    int heading_index) const {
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
    textured = std::max(textured, texturedFraction(im.edges, params_.texture_min_gradient));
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
  if (!r.accepted && r.inliers < params_.min_inliers && params_.guided_matching &&
      params_.retry_ambiguous) {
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
  r.featureless = textured < params_.featureless_fraction;
  if (!r.accepted && r.featureless) {
    r.reason = std::string(views.size() > 1 ? "featureless views" : "featureless view") + " (" +
               percent(textured) + " of the pixels on an edge, under " +
               percent(params_.featureless_fraction) + "): " + r.reason;
  }
  return r;
}

LocalizationResult MapLocalizer::localizeMatches(const std::vector<ViewMatches>& views,
                                                 const LocalizeOptions& options) const {
  if (views.empty()) throw LocalizerInputError("localizeMatches: no views");
  checkOptions(options);
  Hypothesis h;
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
      if (m.landmark < 0 || m.landmark >= groups_[g].matcher.landmarkCount() ||
          !m.uv.allFinite()) {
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
    const std::vector<double>& offsets, const std::vector<Hypothesis>& hyps,
    const std::vector<std::vector<std::vector<LandmarkMatch>>>& matches,
    const std::vector<const PreparedImage*>& images, const LocalizeOptions& o) const {
  const LocalizerParams& p = params_;
  const CameraInfo& cam = map_.camera;
  const double area = static_cast<double>(cam.width) * cam.height;
  const int cells = nx_ * ny_;
  const double step_t = common::deg2rad(p.heading_step_deg);
  const int kt = static_cast<int>(std::floor(p.heading_search_deg / p.heading_step_deg + 1e-9));
  const double eps = p.outlier_fraction;
  const double log_out = std::log(eps / area);
  // A heading hint without a prior is a soft prior on the heading (see heading_hint_sigma_deg):
  // it settles where along the sideways-and-turn ridge of a single view the estimate lies.
  std::optional<PosePrior> prior = o.prior;
  if (!prior && o.heading_hint && p.heading_hint_sigma_deg > 0.0) {
    prior.emplace();
    prior->mean(2) = common::wrapAngle(*o.heading_hint);
    prior->information(2, 2) = 1.0 / std::pow(common::deg2rad(p.heading_hint_sigma_deg), 2);
  }

  // Per hypothesis: its observations (with grid table references) and posterior.
  struct ObsRef {
    int group, landmark;
    double ref_theta;
  };
  struct HypState {
    std::vector<PoseObservation> obs;
    std::vector<ObsRef> refs;
    std::optional<PosePosterior> post;
    std::vector<int> per_view;
  };
  std::vector<HypState> hs(hyps.size());
  bool any = false;
  for (size_t h = 0; h < hyps.size(); ++h) {
    hs[h].per_view.assign(offsets.size(), 0);
    for (size_t k = 0; k < offsets.size(); ++k) {
      const int g = hyps[h].view_group[k];
      for (const auto& m : matches[k][g]) {
        hs[h].obs.push_back({&groups_[g].predictors[m.landmark], m.uv, offsets[k]});
        hs[h].refs.push_back({g, m.landmark, map_.headings[g].reference_theta});
        ++hs[h].per_view[k];
      }
    }
    any = any || !hs[h].obs.empty();
    // The support radius is the group's of view 0 (groups are learned with one spacing).
    hs[h].post.emplace(hs[h].obs, eps, area, p.min_sigma_px, groups_[hyps[h].g0].support,
                       prior, attitudePrior());
  }
  // A start pose is verified by guided matching even when nothing matched bottom-up.
  const bool from_start = o.start && p.verify_start && p.guided_matching && !images.empty();
  if (!any && !from_start) return rejected(hyps, o, "no landmark matched");

  // Coarse grid: every cell within the hypothesis group's bounds, every sampled heading.
  struct Start {
    double score;
    int h, cx, cy, t;
  };
  std::vector<Start> all;
  for (size_t h = 0; h < hyps.size(); ++h) {
    const HypState& st = hs[h];
    if (st.obs.empty()) continue;
    const PoseBounds& b = map_.headings[hyps[h].g0].bounds;
    const double m = p.bounds_margin_m + 1e-9;
    const int n = static_cast<int>(st.obs.size());
    // Per observation: S^-1 (grid-widened) and the log of its Gaussian's normalization.
    std::vector<Eigen::Matrix2d> si(n);
    std::vector<double> lnorm(n);
    const double var = p.min_sigma_px * p.min_sigma_px + p.grid_sigma_px * p.grid_sigma_px;
    for (int i = 0; i < n; ++i) {
      Eigen::Matrix2d S = st.obs[i].model->covariance();
      S.diagonal().array() += var;
      si[i] = S.inverse();
      lnorm[i] = std::log1p(-eps) - std::log(2.0 * common::kPi) - 0.5 * std::log(S.determinant());
    }
    // Cells of the grid inside this hypothesis' bounds.
    std::vector<char> inside(cells, 0);
    for (int c = 0; c < cells; ++c) {
      const double x = x0_ + step_ * (c % nx_), y = y0_ + step_ * (c / nx_);
      inside[c] = x >= b.x_min - m && x <= b.x_max + m && y >= b.y_min - m && y <= b.y_max + m;
    }
    std::vector<double> score(cells);
    for (int t = -kt; t <= kt; ++t) {
      const double theta = hyps[h].theta_center + t * step_t;
      std::fill(score.begin(), score.end(), n * std::log(area));
      // One observation at a time over all cells (contiguous tables). Each term is the larger
      // of its two mixture components, at most log 2 under the mixture: the grid only picks
      // where to start.
      for (int i = 0; i < n; ++i) {
        const Group& g = groups_[st.refs[i].group];
        const size_t off = static_cast<size_t>(st.refs[i].landmark) * cells;
        const float* U = g.u.data() + off;
        const float* V = g.v.data() + off;
        const float* LV = g.logv.data() + off;
        // The turn from the observation's reference heading to its view's heading.
        const double d = common::angleDiff(theta + st.obs[i].heading_offset, st.refs[i].ref_theta);
        const double cs = std::cos(d), sn = std::sin(d);
        const double zx = st.obs[i].z.x(), zy = st.obs[i].z.y();
        const double s00 = 0.5 * si[i](0, 0), s01 = si[i](0, 1), s11 = 0.5 * si[i](1, 1);
        const double ln = lnorm[i];
        for (int c = 0; c < cells; ++c) {
          const double a = (U[c] - cam.cx) / cam.fx, bb = (V[c] - cam.cy) / cam.fy;
          const double den = cs - a * sn;
          double lg = log_out;
          if (den > 1e-3) {
            const double ex = zx - (cam.cx + cam.fx * (a * cs + sn) / den);
            const double ey = zy - (cam.cy + cam.fy * bb / den);
            lg = ln + LV[c] - (s00 * ex * ex + s01 * ex * ey + s11 * ey * ey);
          }
          score[c] += std::max(lg, log_out);
        }
      }
      for (int c = 0; c < cells; ++c) {
        if (!inside[c]) continue;
        const int cx = c % nx_, cy = c / nx_;
        double sc = score[c];
        if (prior) {
          Eigen::Vector3d dx(x0_ + step_ * cx - prior->mean(0), y0_ + step_ * cy - prior->mean(1),
                             common::angleDiff(theta, prior->mean(2)));
          sc -= 0.5 * dx.dot(prior->information * dx);
        }
        // Hypotheses hold different matches: they are compared by the ratio against "all
        // matches are outliers" (each match's density times the image area, the n log(area)
        // above), not by the raw density.
        all.push_back({sc, static_cast<int>(h), cx, cy, t});
      }
    }
  }
  // Only the cells within start_gap of the best can start an optimisation.
  if (!all.empty()) {
    double top = -kInf;
    for (const Start& a : all) top = std::max(top, a.score);
    all.erase(std::remove_if(all.begin(), all.end(),
                             [&](const Start& a) { return a.score < top - p.start_gap; }),
              all.end());
  }
  // Best first, popped from a heap: only the few that become starts are ever ordered.
  const auto lower = [](const Start& a, const Start& b) { return a.score < b.score; };
  std::make_heap(all.begin(), all.end(), lower);
  std::vector<Start> starts;
  while (!all.empty()) {
    std::pop_heap(all.begin(), all.end(), lower);
    const Start s = all.back();
    all.pop_back();
    bool near = false;
    for (const Start& q : starts) {
      if (q.h == s.h && std::abs(q.cx - s.cx) <= 2 && std::abs(q.cy - s.cy) <= 2 &&
          std::abs(q.t - s.t) <= 2) {
        near = true;
        break;
      }
    }
    if (near) continue;
    starts.push_back(s);
    if (static_cast<int>(starts.size()) >= p.starts) break;
  }

  // Local optimisation from each start: widened first, then the true likelihood.
  auto boundsOf = [&](int h, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
    const PoseBounds& b = map_.headings[hyps[h].g0].bounds;
    const double m = p.bounds_margin_m;
    const double w = common::deg2rad(p.heading_search_deg) + 2.0 * step_t;
    *lo = {b.x_min - m, b.y_min - m, hyps[h].theta_center - w};
    *hi = {b.x_max + m, b.y_max + m, hyps[h].theta_center + w};
  };
  struct Optimum {
    double lp;
    int h;
    Eigen::Vector3d x;
  };
  std::vector<Optimum> optima;
  for (const Start& s : starts) {
    Eigen::Vector3d lo, hi;
    boundsOf(s.h, &lo, &hi);
    Eigen::Vector3d x(x0_ + step_ * s.cx, y0_ + step_ * s.cy,
                      hyps[s.h].theta_center + s.t * step_t);
    const PosePosterior& post = *hs[s.h].post;
    if (p.anneal_sigma_px > 0.0) x = optimise(post, x, lo, hi, p.anneal_sigma_px, p.max_evaluations);
    x = optimise(post, x, lo, hi, 0.0, p.max_evaluations);
    optima.push_back({post.logPosterior(x) + post.observations().size() * std::log(area), s.h, x});
  }
  if (optima.empty() && !from_start) return rejected(hyps, o, "no landmark matched");
  std::sort(optima.begin(), optima.end(),
            [](const Optimum& a, const Optimum& b) { return a.lp > b.lp; });

  // A pose hypothesis after guided matching: its posterior and the evidence for it.
  struct Verified {
    int h = -1;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    std::optional<PosePosterior> post;  // empty: the bottom-up posterior of hypothesis h
    std::vector<int> per_view;
    struct Found {
      int group, landmark;
      Eigen::Vector2d uv;
      double offset;  // the view's heading offset
    };
    std::vector<Found> found_landmarks;  // expected in view and found
    std::vector<LandmarkSighting> sightings;  // expected in view, found or not
    int in_view = 0, found = 0;
    double best_view_fit = 1.0;  // highest found / expected over the views (see below)
    PosteriorSummary sum;
    double score = -kInf;  // log-likelihood ratio incl. the detection terms
  };
  const bool guided = p.guided_matching && !images.empty();
  const double pf = p.guided_false_detection;
  auto verify = [&](const Optimum& opt, int rounds) {
    Verified v;
    v.h = opt.h;
    v.x = opt.x;
    v.per_view = hs[opt.h].per_view;
    if (!guided) {
      v.sum = hs[opt.h].post->summarize(v.x);
      v.score = v.sum.log_likelihood_ratio;
      return v;
    }
    // Guided matching: every landmark predicted in view, searched for around its prediction;
    // the estimate is refined with what was found, and the search repeated from there: at
    // least `rounds` times, and (full verifications) on while the refinement still moves it.
    const int ph = map_.tracking.patch_half;
    const int max_rounds =
        rounds < p.guided_rounds ? rounds : std::max(rounds, p.guided_max_rounds);
    std::vector<double> seen;
    double detection = 0.0;  // the detection evidence of the last round
    const ViewAttitudePrior ap = attitudePrior();
    for (int round = 0; round < max_rounds; ++round) {
      // Where the camera's tilt and roll put the landmarks: the attitudes most probable under
      // the last posterior (the bottom-up one at first).
      const std::vector<ViewAttitude> atts =
          (round == 0 ? *hs[opt.h].post : *v.post).attitudes(v.x);
      std::vector<PoseObservation> obs;
      std::vector<int> counts(offsets.size(), 0);
      v.in_view = v.found = 0;
      v.found_landmarks.clear();
      v.sightings.clear();
      v.best_view_fit = -1.0;
      detection = 0.0;
      for (size_t k = 0; k < offsets.size(); ++k) {
        const int in_view0 = v.in_view, found0 = v.found;
        const int g = hyps[v.h].view_group[k];
        const Group& grp = groups_[g];
        const HeadingMap& hm = map_.headings[g];
        grp.seenFractions(v.x(0), v.x(1), &seen);
        ViewAttitude att;
        for (const ViewAttitude& a : atts)
          if (a.heading_offset == offsets[k]) att = a;
        for (size_t l = 0; l < hm.landmarks.size(); ++l) {
          const auto at = grp.predictInImage(l, v.x(0), v.x(1), v.x(2) + offsets[k], cam, ph);
          if (!at) continue;
          const Eigen::Vector2d uv = *at + att.shiftAt(*at, ap);
          const int ti = nearestTemplateIndex(hm.landmarks[l], v.x(0), v.x(1));
          const int radius = grp.radius[l];
          const auto m = grp.matcher.matchNear(*images[k], static_cast<int>(l), ti, uv, radius);
          // Expected to be found: seen from most training poses near here (not hidden, e.g.
          // by an obstacle, from part of them).
          const double pd = p.guided_detection * seen[l];
          if (pd > pf) {
            ++v.in_view;
            detection += m ? std::log(pd / pf) : std::log((1.0 - pd) / (1.0 - pf));
            LandmarkSighting sg;
            sg.view = static_cast<int>(k);
            sg.heading_id = hm.heading_id;
            sg.landmark_id = hm.landmarks[l].id;
            sg.predicted = uv;
            sg.radius_px = radius;
            sg.detection_probability = pd;
            v.sightings.push_back(sg);
          }
          if (!m) continue;
          if (pd > pf) {
            ++v.found;
            v.found_landmarks.push_back({g, static_cast<int>(l), m->uv, offsets[k]});
            v.sightings.back().found = true;
            v.sightings.back().at = m->uv;
            v.sightings.back().correlation = m->correlation;
          }
          obs.push_back({&grp.predictors[l], m->uv, offsets[k],
                         (2.0 * radius + 1.0) * (2.0 * radius + 1.0)});
          ++counts[k];
        }
        // The bottom-up matches are left out: a landmark matched bottom-up but not found near
        // its prediction is a mismatch under this pose (or out of view), already counted as a
        // miss if it was expected; as an outlier it would be counted twice.
        if (v.in_view > in_view0) {
          v.best_view_fit = std::max(v.best_view_fit, static_cast<double>(v.found - found0) /
                                                          (v.in_view - in_view0));
        }
      }
      if (v.best_view_fit < 0.0) v.best_view_fit = 1.0;  // nothing expected: no test
      v.post.emplace(std::move(obs), eps, area, p.min_sigma_px,
                     groups_[hyps[v.h].g0].support, prior, attitudePrior());
      Eigen::Vector3d lo, hi;
      boundsOf(v.h, &lo, &hi);
      const Eigen::Vector3d searched_at = v.x;
      v.x = optimise(*v.post, v.x, lo, hi, 0.0, p.max_evaluations);
      v.per_view = counts;
      const Eigen::Vector3d moved = v.x - searched_at;
      if (round + 1 >= rounds && moved.head<2>().norm() < p.guided_converged_m &&
          std::abs(moved(2)) < common::deg2rad(p.guided_converged_deg))
        break;
    }
    v.sum = v.post->summarize(v.x);
    // Detection evidence: a landmark predicted in view is found near its prediction with
    // probability guided_detection if the pose is right, guided_false_detection if not; so
    // many misses speak against a pose that a few chance matches would support.
    v.score = v.sum.log_likelihood_ratio + detection;
    return v;
  };
  // The best distinct optima are verified; the best verified one is the estimate.
  Verified best;
  int verified = 0;
  std::vector<std::pair<Eigen::Vector3d, double>> scored;  // every fully verified pose
  for (size_t i = 0; i < optima.size() && verified < std::max(1, guided ? p.verify_hypotheses : 1);
       ++i) {
    bool repeated = false;
    for (size_t j = 0; j < i; ++j) {
      const Eigen::Vector3d d = optima[i].x - optima[j].x;
      repeated = repeated || (optima[i].h == optima[j].h && d.head<2>().norm() < 2.0 * step_ &&
                              std::abs(d(2)) < 2.0 * step_t);
    }
    if (repeated) continue;
    ++verified;
    Verified v = verify(optima[i], p.guided_rounds);
    scored.emplace_back(v.x, v.score);
    if (v.score > best.score) best = std::move(v);
  }
  // Where the robot believes it is (LocalizeOptions::start), verified like the optima: when the
  // bottom-up matches miss the place (a periodic texture, a view whose candidates match little)
  // the guided search from near it still finds the landmarks in view.
  if (from_start) {
    size_t h = 0;
    for (size_t k = 1; k < hyps.size(); ++k) {
      if (std::abs(common::angleDiff(o.start->theta, hyps[k].theta_center)) <
          std::abs(common::angleDiff(o.start->theta, hyps[h].theta_center)))
        h = k;
    }
    Eigen::Vector3d lo, hi;
    boundsOf(static_cast<int>(h), &lo, &hi);
    Eigen::Vector3d x(
        o.start->x, o.start->y,
        hyps[h].theta_center + common::angleDiff(o.start->theta, hyps[h].theta_center));
    x = x.cwiseMax(lo).cwiseMin(hi);
    ++verified;
    Verified v = verify(Optimum{0.0, static_cast<int>(h), x}, p.guided_rounds);
    scored.emplace_back(v.x, v.score);
    if (v.score > best.score) best = std::move(v);
  }
  if (best.h < 0) return rejected(hyps, o, "no landmark matched");
  // Aliasing: a periodic texture (or rows of alike corners) explains a pose turned by its
  // period almost as well as the true one. When the best hypothesis leaves expected landmarks
  // unfound, the neighbouring headings are verified too (the guided refinement then settles
  // the position).
  if (guided && best.in_view > 0 && best.found < p.alias_found_fraction * best.in_view) {
    // One round each (search and refine); the best of them gets the full verification.
    const Verified first = best;
    std::optional<Optimum> better;
    double better_score = first.score;
    for (int k = -p.alias_steps; k <= p.alias_steps; ++k) {
      if (k == 0) continue;
      Optimum shifted{0.0, first.h, first.x};
      shifted.x(2) += k * step_t;
      ++verified;
      const Verified v = verify(shifted, 1);
      if (v.score > better_score) {
        better_score = v.score;
        better = Optimum{0.0, v.h, v.x};
      }
    }
    if (better) {
      Verified v = verify(*better, p.guided_rounds);
      scored.emplace_back(v.x, v.score);
      if (v.score > best.score) best = std::move(v);
    }
  }

  // Twins: where the found landmarks' look-alikes were seen, the same view fits as well. The
  // twins' models, given the image points of the landmarks they stand for, place that pose;
  // it is verified (a rival for the ambiguity test, or the better estimate).
  if (guided && p.twin_min_votes > 0) {
    std::vector<Eigen::Vector2d> shifts;
    for (const auto& f : best.found_landmarks)
      for (const TwinShift& t : groups_[f.group].twins[f.landmark]) shifts.push_back(t.shift);
    const double radius = 0.5 * p.ambiguity_distance_m;
    const auto places = consensusShifts(shifts, radius, p.twin_min_votes, p.twin_shifts);
    // What the shifted poses start from (best may be replaced by one of them).
    const int h0 = best.h;
    const Eigen::Vector3d x0 = best.x;
    const auto found = places.empty() ? decltype(best.found_landmarks){} : best.found_landmarks;
    for (const Eigen::Vector2d& d : places) {
      std::vector<PoseObservation> obs;
      for (const auto& f : found) {
        for (const TwinShift& t : groups_[f.group].twins[f.landmark]) {
          if ((t.shift - d).norm() <= radius)
            obs.push_back({&groups_[f.group].predictors[t.twin], f.uv, f.offset, 0.0});
        }
      }
      Optimum shifted{0.0, h0, x0};
      shifted.x.head<2>() += d;
      Eigen::Vector3d lo, hi;
      boundsOf(h0, &lo, &hi);
      const PosePosterior twins(std::move(obs), eps, area, p.min_sigma_px,
                                groups_[hyps[h0].g0].support, prior, attitudePrior());
      shifted.x = optimise(twins, shifted.x, lo, hi, 0.0, p.max_evaluations);
      // One round first (most twin places are far worse): only a contender gets the full
      // verification.
      ++verified;
      Verified v = verify(shifted, 1);
      if (v.score > best.score - 2.0 * p.ambiguity_margin && p.guided_rounds > 1)
        v = verify(Optimum{0.0, v.h, v.x}, p.guided_rounds);
      scored.emplace_back(v.x, v.score);
      if (v.score > best.score) best = std::move(v);
    }
  }

  // The ridge: a view of far surfaces hardly tells a sideways step from a turn, and along that
  // line the guided refinement stops at local optima (lab views looking 5 m east were placed
  // 20-70 cm sideways and 8-14 degrees turned from where the robot faced, while the right pose
  // scored 20-75 higher). When the estimate is turned from the heading searched around (the
  // hint, else the map's) by more than ridge_min_turn_deg, poses along the line where it trades
  // position for heading, on the side that turns it back, are verified too; the better one is
  // the estimate. They are not rivals for the ambiguity test: on 45 of 1860 lab views, right
  // ones, a ridge pose 30 cm away scored within its margin.
  if (guided && p.ridge_steps > 0 && best.post) {
    const double turned = common::angleDiff(best.x(2), hyps[best.h].theta_center);
    Eigen::FullPivLU<Eigen::Matrix3d> inv(best.sum.information);
    if (std::abs(turned) > common::deg2rad(p.ridge_min_turn_deg) && inv.rank() == 3) {
      // The heading's regression on the position: b = C_theta,xy C_xy^-1 (rad per m). Along b
      // the position is traded for heading most; a step there turns by |b| per metre (1/|b|:
      // the depth of what the view shows).
      const Eigen::Matrix3d c = inv.inverse();
      const Eigen::RowVector2d b = c.block<1, 2>(2, 0) * c.topLeftCorner<2, 2>().inverse();
      if (b.norm() > 1e-3) {
        const Eigen::Vector2d u = b.transpose() / b.norm();
        // Unit step in position, turning back towards the centre.
        const double back = turned > 0 ? -1.0 : 1.0;
        const Eigen::Vector3d dir = back * Eigen::Vector3d(u.x(), u.y(), b.norm());
        const int h0 = best.h;
        const Eigen::Vector3d x0 = best.x;
        Eigen::Vector3d lo, hi;
        boundsOf(h0, &lo, &hi);
        for (int k = 1; k <= p.ridge_steps; ++k) {
          const Eigen::Vector3d x = x0 + k * p.ridge_step_m * dir;
          if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) break;
          ++verified;
          Verified v = verify(Optimum{0.0, h0, x}, 1);
          if (v.score <= best.score - 2.0 * p.ambiguity_margin) continue;
          v = verify(Optimum{0.0, v.h, v.x}, p.guided_rounds);
          if (v.score > best.score) best = std::move(v);
        }
      }
    }
  }

  const PosePosterior* final_post = best.post ? &*best.post : &*hs[best.h].post;
  const PosteriorSummary& sum = best.sum;
  LocalizationResult res;
  res.pose = common::Pose2(best.x(0), best.x(1), best.x(2));
  res.log_likelihood = sum.log_likelihood;
  res.log_likelihood_ratio = best.score;
  res.landmarks_matched = static_cast<int>(final_post->observations().size());
  res.landmarks_in_view = best.in_view;
  res.landmarks_found = best.found;
  res.inliers = sum.inliers;
  res.heading_id = map_.headings[hyps[best.h].g0].heading_id;
  res.matched_per_view = best.per_view;
  res.starts = static_cast<int>(starts.size());
  // The best rival: a verified pose elsewhere (a periodic texture explains a pose shifted by its
  // period about as well as the right one).
  res.rival_log_likelihood_ratio = -kInf;
  for (const auto& [x, score] : scored) {
    if ((x.head<2>() - best.x.head<2>()).norm() > p.ambiguity_distance_m)
      res.rival_log_likelihood_ratio = std::max(res.rival_log_likelihood_ratio, score);
  }
  res.hypotheses = verified;
  res.sightings = std::move(best.sightings);
  Eigen::FullPivLU<Eigen::Matrix3d> lu(sum.information);
  if (lu.rank() == 3) {
    res.covariance = lu.inverse();
  } else {
    res.covariance = rejected(hyps, o, "").covariance;
  }
  // Every acceptance test on its own; the reason is the first that fails.
  std::string inliers_test, ratio_test, fit_test, rank_test, ambiguity_test, edge_test;
  if (sum.inliers < p.min_inliers) {
    inliers_test = "too few inliers (" + std::to_string(sum.inliers) + " < " +
                   std::to_string(p.min_inliers) + ")";
  }
  if (best.score < p.min_log_likelihood_ratio) {
    ratio_test = "log-likelihood ratio " + std::to_string(best.score) + " < " +
                 std::to_string(p.min_log_likelihood_ratio) + " (" + std::to_string(best.found) +
                 " of " + std::to_string(best.in_view) + " landmarks in view found)";
  }
  if (best.best_view_fit < p.min_found_fraction - 1e-9) {
    fit_test = "only " + std::to_string(best.found) + " of " + std::to_string(best.in_view) +
               " landmarks expected in view found (best view: " +
               std::to_string(static_cast<int>(std::lround(100 * best.best_view_fit))) + " %)";
  }
  if (lu.rank() < 3) rank_test = "pose not constrained (singular information)";
  if (guided && best.score - res.rival_log_likelihood_ratio < p.ambiguity_margin) {
    ambiguity_test = "ambiguous: a pose " +
                     std::to_string(static_cast<int>(std::lround(
                         100 * p.ambiguity_distance_m))) +
                     "+ cm away scores within " + std::to_string(p.ambiguity_margin) +
                     " (ratio " + std::to_string(res.rival_log_likelihood_ratio) + ")";
  }
  {
    // An optimum on the edge of the searched poses is not a maximum of the posterior: the
    // image is explained better by a pose outside them (e.g. a heading beyond the hint's range
    // traded for a sideways shift, which a wall seen in one image cannot tell apart).
    Eigen::Vector3d lo, hi;
    boundsOf(best.h, &lo, &hi);
    const Eigen::Vector3d tol(1e-3, 1e-3, 1e-3);
    const char* names[3] = {"x", "y", "heading"};
    for (int i = 0; i < 3 && edge_test.empty(); ++i) {
      if (best.x(i) - lo(i) < tol(i) || hi(i) - best.x(i) < tol(i)) {
        edge_test = std::string("estimate on the edge of the searched ") + names[i] +
                    " range (the best pose lies outside it)";
      }
    }
  }
  for (const std::string* t :
       {&inliers_test, &ratio_test, &fit_test, &rank_test, &ambiguity_test, &edge_test}) {
    if (res.reason.empty()) res.reason = *t;
  }
  res.passes_except_ratio = inliers_test.empty() && fit_test.empty() && rank_test.empty() &&
                            ambiguity_test.empty() && edge_test.empty();
  res.accepted = res.reason.empty();
  return res;
}

}  // namespace tether::landmarks
