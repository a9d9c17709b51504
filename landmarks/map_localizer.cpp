#include "landmarks/map_localizer.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/angle.h"

namespace tether::landmarks {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Median nearest-neighbour spacing of the training poses of a group, from the landmark whose
// model has the most centres (the centres are the training poses that saw it).
double trainingSpacing(const HeadingMap& g) {
  const LandmarkModel* most = nullptr;
  for (const auto& lm : g.landmarks)
    if (!most || lm.rbf.size() > most->rbf.size()) most = &lm;
  if (!most || most->rbf.size() < 2) return 0.0;
  const Eigen::MatrixXd& c = most->rbf.centres();
  std::vector<double> nn;
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    double best = kInf;
    for (Eigen::Index j = 0; j < c.rows(); ++j)
      if (j != i) best = std::min(best, (c.row(i) - c.row(j)).norm());
    if (best > 1e-9) nn.push_back(best);
  }
  return median(nn);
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
  opt.set_ftol_abs(1e-7);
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
    Group g{LandmarkMatcher(h, map_.tracking.patch_half, params_.matcher), {}, 0.3, {}, {}, {}};
    for (const auto& lm : h.landmarks) g.predictors.emplace_back(lm);
    if (params_.support_radius_m > 0.0) {
      g.support = params_.support_radius_m;
    } else {
      const double s = trainingSpacing(h);
      g.support = s > 0.0 ? 1.5 * s : 0.3;
    }
    const int nl = static_cast<int>(h.landmarks.size());
    g.u.resize(static_cast<size_t>(nl) * cells);
    g.v.resize(g.u.size());
    g.logv.resize(g.u.size());
#pragma omp parallel for schedule(dynamic)
    for (int l = 0; l < nl; ++l) {
      for (int c = 0; c < cells; ++c) {
        const double x = x0_ + step_ * (c % nx_), y = y0_ + step_ * (c / nx_);
        const Eigen::Vector2d uv = g.predictors[l].predictAtReference(x, y);
        const double d = g.predictors[l].distanceToSupport(x, y);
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
  const PreparedImage im = LandmarkMatcher::prepare(image, map_.attention, params_.matcher);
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
  std::vector<const cv::Mat*> images;
  int candidates = 0;
  for (size_t k = 0; k < views.size(); ++k) {
    images.push_back(&views[k].image);
    const PreparedImage im =
        LandmarkMatcher::prepare(views[k].image, map_.attention, params_.matcher);
    candidates += static_cast<int>(im.candidates.size());
    std::vector<char> done(groups_.size(), 0);
    for (const auto& h : hyps) {
      const int g = h.view_group[k];
      if (done[g]) continue;
      done[g] = 1;
      matches[k][g] = groups_[g].matcher.match(im);
    }
  }
  LocalizationResult r = solve(offsets, hyps, matches, images, options);
  r.candidates = candidates;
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
    const std::vector<const cv::Mat*>& images, const LocalizeOptions& o) const {
  const LocalizerParams& p = params_;
  const CameraInfo& cam = map_.camera;
  const double area = static_cast<double>(cam.width) * cam.height;
  const int cells = nx_ * ny_;
  const double step_t = common::deg2rad(p.heading_step_deg);
  const int kt = static_cast<int>(std::floor(p.heading_search_deg / p.heading_step_deg + 1e-9));
  const double eps = p.outlier_fraction;
  const double log_out = std::log(eps / area);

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
                       o.prior);
  }
  if (!any) return rejected(hyps, o, "no landmark matched");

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
    for (int t = -kt; t <= kt; ++t) {
      const double theta = hyps[h].theta_center + t * step_t;
      // The turn from each observation's reference heading to its view's heading.
      std::vector<double> cs(n), sn(n);
      for (int i = 0; i < n; ++i) {
        const double d = common::angleDiff(theta + st.obs[i].heading_offset, st.refs[i].ref_theta);
        cs[i] = std::cos(d);
        sn[i] = std::sin(d);
      }
      for (int c = 0; c < cells; ++c) {
        const int cx = c % nx_, cy = c / nx_;
        const double x = x0_ + step_ * cx, y = y0_ + step_ * cy;
        if (x < b.x_min - m || x > b.x_max + m || y < b.y_min - m || y > b.y_max + m) continue;
        double score = 0.0;
        for (int i = 0; i < n; ++i) {
          const Group& g = groups_[st.refs[i].group];
          const size_t k = static_cast<size_t>(st.refs[i].landmark) * cells + c;
          const double a = (g.u[k] - cam.cx) / cam.fx, bb = (g.v[k] - cam.cy) / cam.fy;
          double a2, b2;
          if (!turnNormalised(a, bb, cs[i], sn[i], &a2, &b2)) {
            score += log_out;
            continue;
          }
          const Eigen::Vector2d e(st.obs[i].z.x() - (cam.cx + cam.fx * a2),
                                  st.obs[i].z.y() - (cam.cy + cam.fy * b2));
          const double lg = lnorm[i] + g.logv[k] - 0.5 * e.dot(si[i] * e);
          const double mx = std::max(lg, log_out);
          score += mx + std::log1p(std::exp(std::min(lg, log_out) - mx));
        }
        if (o.prior) {
          Eigen::Vector3d dx(x - o.prior->mean(0), y - o.prior->mean(1),
                             common::angleDiff(theta, o.prior->mean(2)));
          score -= 0.5 * dx.dot(o.prior->information * dx);
        }
        // Hypotheses hold different matches: compare them by the ratio against "all matches are
        // outliers" (each match's density times the image area), not by the raw density.
        all.push_back({score + n * std::log(area), static_cast<int>(h), cx, cy, t});
      }
    }
  }
  std::sort(all.begin(), all.end(), [](const Start& a, const Start& b) { return a.score > b.score; });
  std::vector<Start> starts;
  for (const Start& s : all) {
    if (s.score < all.front().score - p.start_gap) break;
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
  double best_lp = -kInf;
  int best_h = -1;
  Eigen::Vector3d best_x = Eigen::Vector3d::Zero();
  for (const Start& s : starts) {
    Eigen::Vector3d lo, hi;
    boundsOf(s.h, &lo, &hi);
    Eigen::Vector3d x(x0_ + step_ * s.cx, y0_ + step_ * s.cy,
                      hyps[s.h].theta_center + s.t * step_t);
    const PosePosterior& post = *hs[s.h].post;
    if (p.anneal_sigma_px > 0.0) x = optimise(post, x, lo, hi, p.anneal_sigma_px, p.max_evaluations);
    x = optimise(post, x, lo, hi, 0.0, p.max_evaluations);
    const double lp = post.logPosterior(x) + post.observations().size() * std::log(area);
    if (lp > best_lp) {
      best_lp = lp;
      best_h = s.h;
      best_x = x;
    }
  }
  if (best_h < 0) return rejected(hyps, o, "no landmark matched");

  // Guided matching: every landmark predicted in view, searched for around its prediction.
  const PosePosterior* final_post = &*hs[best_h].post;
  std::optional<PosePosterior> guided_post;
  std::vector<int> per_view = hs[best_h].per_view;
  if (p.guided_matching && !images.empty()) {
    std::vector<PoseObservation> obs;
    std::vector<int> counts(offsets.size(), 0);
    const int h = map_.tracking.patch_half;
    const int r = p.guided_radius_px;
    for (size_t k = 0; k < offsets.size(); ++k) {
      const int g = hyps[best_h].view_group[k];
      const Group& grp = groups_[g];
      const HeadingMap& hm = map_.headings[g];
      std::vector<char> found(hm.landmarks.size(), 0);
      for (size_t l = 0; l < hm.landmarks.size(); ++l) {
        Eigen::Vector2d uv;
        if (!grp.predictors[l].predict(best_x(0), best_x(1), best_x(2) + offsets[k], &uv)) continue;
        if (uv.x() < h + 1 || uv.y() < h + 1 || uv.x() > cam.width - h - 2 ||
            uv.y() > cam.height - h - 2)
          continue;
        if (grp.predictors[l].distanceToSupport(best_x(0), best_x(1)) > grp.support) continue;
        const int ti = nearestTemplateIndex(hm.landmarks[l], best_x(0), best_x(1));
        const auto m = grp.matcher.matchNear(*images[k], static_cast<int>(l), ti, uv, r);
        if (!m) continue;
        found[l] = 1;
        obs.push_back({&grp.predictors[l], m->uv, offsets[k]});
        ++counts[k];
      }
      // Bottom-up matches of landmarks the guided search did not find stay in.
      for (const auto& m : matches[k][g]) {
        if (found[m.landmark]) continue;
        obs.push_back({&grp.predictors[m.landmark], m.uv, offsets[k]});
        ++counts[k];
      }
    }
    guided_post.emplace(std::move(obs), eps, area, p.min_sigma_px, groups_[hyps[best_h].g0].support,
                        o.prior);
    Eigen::Vector3d lo, hi;
    boundsOf(best_h, &lo, &hi);
    best_x = optimise(*guided_post, best_x, lo, hi, 0.0, p.max_evaluations);
    final_post = &*guided_post;
    per_view = counts;
  }

  const PosteriorSummary sum = final_post->summarize(best_x);
  LocalizationResult res;
  res.pose = common::Pose2(best_x(0), best_x(1), best_x(2));
  res.log_likelihood = sum.log_likelihood;
  res.log_likelihood_ratio = sum.log_likelihood_ratio;
  res.landmarks_matched = static_cast<int>(final_post->observations().size());
  res.inliers = sum.inliers;
  res.heading_id = map_.headings[hyps[best_h].g0].heading_id;
  res.matched_per_view = per_view;
  res.starts = static_cast<int>(starts.size());
  Eigen::FullPivLU<Eigen::Matrix3d> lu(sum.information);
  if (lu.rank() == 3) {
    res.covariance = lu.inverse();
  } else {
    res.covariance = rejected(hyps, o, "").covariance;
  }
  if (sum.inliers < p.min_inliers) {
    res.reason = "too few inliers (" + std::to_string(sum.inliers) + " < " +
                 std::to_string(p.min_inliers) + ")";
  } else if (sum.log_likelihood_ratio < p.min_log_likelihood_ratio) {
    res.reason = "log-likelihood ratio " + std::to_string(sum.log_likelihood_ratio) + " < " +
                 std::to_string(p.min_log_likelihood_ratio);
  } else if (lu.rank() < 3) {
    res.reason = "pose not constrained (singular information)";
  }
  res.accepted = res.reason.empty();
  return res;
}

}  // namespace tether::landmarks
