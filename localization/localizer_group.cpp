#include "localization/localizer_group.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "landmarks/map_area.h"

namespace tether::localization {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Median nearest-neighbour spacing of the training poses of a group, from the landmark whose
// model has the most centres (the centres are the training poses that saw it).
double trainingSpacing(const landmarks::HeadingMap& g) {
  const landmarks::LandmarkModel* most = nullptr;
  for (const auto& lm : g.landmarks)
    if (!most || lm.rbf.size() > most->rbf.size()) most = &lm;
  if (!most) return 0.0;
  const Eigen::MatrixXd& c = most->rbf.centres();
  std::vector<Eigen::Vector2d> poses;
  for (Eigen::Index i = 0; i < c.rows(); ++i) poses.emplace_back(c(i, 0), c(i, 1));
  return landmarks::medianSpacing(poses);
}

// The guided search covers the model's own spread: 2.5 sigma of its larger axis.
int guidedRadius(const landmarks::LandmarkModel& lm, const LocalizerParams& p) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(lm.cv_covariance);
  const double sd = std::sqrt(std::max(0.0, es.eigenvalues()(1)) +
                              p.likelihood.min_sigma_px * p.likelihood.min_sigma_px);
  return std::clamp(static_cast<int>(std::ceil(2.5 * sd)), p.verification.guided_radius_px,
                    p.verification.guided_max_radius_px);
}

// g.poses and g.seen from the models' centres.
void collectTrainingPoses(const landmarks::HeadingMap& h, LocalizerGroup* g) {
  const int nl = static_cast<int>(h.landmarks.size());
  std::vector<std::vector<int>> saw(nl);  // pose indices per landmark
  for (int l = 0; l < nl; ++l) {
    const Eigen::MatrixXd& c = h.landmarks[l].rbf.centres();
    for (Eigen::Index r = 0; r < c.rows(); ++r) {
      const Eigen::Vector2d q(c(r, 0), c(r, 1));
      int at = -1;
      for (size_t i = 0; i < g->poses.size() && at < 0; ++i)
        if ((g->poses[i] - q).norm() < 1e-6) at = static_cast<int>(i);
      if (at < 0) {
        at = static_cast<int>(g->poses.size());
        g->poses.push_back(q);
      }
      saw[l].push_back(at);
    }
  }
  g->seen.assign(static_cast<size_t>(nl) * g->poses.size(), 0);
  for (int l = 0; l < nl; ++l)
    for (int i : saw[l]) g->seen[static_cast<size_t>(l) * g->poses.size() + i] = 1;
}

// g.ray_a, g.ray_b and g.logv: every landmark's prediction and log visibility on every grid
// cell. The grid's scores divide by nothing but the turn's denominator then.
void tabulateGrid(const SearchGrid& grid, const landmarks::CameraInfo& cam, LocalizerGroup* g) {
  const int nl = static_cast<int>(g->predictors.size());
  const int cells = grid.cells();
  g->ray_a.resize(static_cast<size_t>(nl) * cells);
  g->ray_b.resize(g->ray_a.size());
  g->logv.resize(g->ray_a.size());
#pragma omp parallel for schedule(dynamic)
  for (int l = 0; l < nl; ++l) {
    for (int c = 0; c < cells; ++c) {
      const double x = grid.cellX(c), y = grid.cellY(c);
      std::pair<double, size_t> nearest;
      const Eigen::Vector2d uv = g->predictors[l].predictAtReference(x, y, nullptr, &nearest);
      const double d = std::sqrt(nearest.first);
      const double t = d > g->support ? (d - g->support) / g->support : 0.0;
      const size_t k = static_cast<size_t>(l) * cells + c;
      g->ray_a[k] = (static_cast<float>(uv.x()) - cam.cx) / cam.fx;
      g->ray_b[k] = (static_cast<float>(uv.y()) - cam.cy) / cam.fy;
      g->logv[k] = static_cast<float>(-0.5 * t * t);
    }
  }
}

}  // namespace

SearchGrid SearchGrid::over(const landmarks::LandmarkMap& map, const LocalizerParams& params) {
  double xa = kInf, xb = -kInf, ya = kInf, yb = -kInf;
  for (const auto& h : map.headings) {
    if (h.landmarks.empty()) continue;
    xa = std::min(xa, h.bounds.x_min);
    xb = std::max(xb, h.bounds.x_max);
    ya = std::min(ya, h.bounds.y_min);
    yb = std::max(yb, h.bounds.y_max);
  }
  const double m = params.candidates.bounds_margin_m;
  xa -= m, xb += m, ya -= m, yb += m;
  SearchGrid grid;
  grid.step = params.candidates.grid_spacing_m > 0.0
                  ? params.candidates.grid_spacing_m
                  : std::max(params.candidates.grid_min_spacing_m,
                             std::sqrt((xb - xa) * (yb - ya) / params.candidates.grid_cells));
  grid.nx = std::max(1, static_cast<int>(std::floor((xb - xa) / grid.step)) + 1);
  grid.ny = std::max(1, static_cast<int>(std::floor((yb - ya) / grid.step)) + 1);
  grid.x0 = 0.5 * (xa + xb) - 0.5 * grid.step * (grid.nx - 1);
  grid.y0 = 0.5 * (ya + yb) - 0.5 * grid.step * (grid.ny - 1);
  return grid;
}

LocalizerGroup LocalizerGroup::build(const landmarks::HeadingMap& h,
                                     const landmarks::LandmarkMap& map,
                                     const LocalizerParams& params, const SearchGrid& grid) {
  LocalizerGroup g{LandmarkMatcher(h, map.tracking.patch_half, params.matcher),
                   {},
                   {},
                   {},
                   0.3,
                   {},
                   {},
                   {},
                   {},
                   {}};
  for (const auto& lm : h.landmarks) {
    g.predictors.emplace_back(lm);
    g.radius.push_back(guidedRadius(lm, params));
  }
  if (params.refiners.twin_min_votes > 0) {
    TwinParams tp;
    tp.min_correlation = params.refiners.twin_min_correlation;
    tp.min_shift_m = params.acceptance.ambiguity_distance_m;
    g.twins = findTwins(h, g.predictors, tp);
  }
  if (params.likelihood.support_radius_m > 0.0) {
    g.support = params.likelihood.support_radius_m;
  } else {
    const double s = trainingSpacing(h);
    g.support = s > 0.0 ? 1.5 * s : 0.3;
  }
  collectTrainingPoses(h, &g);
  tabulateGrid(grid, map.camera, &g);
  return g;
}

void LocalizerGroup::seenFractions(double x, double y, std::vector<double>* out) const {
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

std::optional<Eigen::Vector2d> LocalizerGroup::predictInImage(size_t l, double x, double y,
                                                              double theta,
                                                              const landmarks::CameraInfo& cam,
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

}  // namespace tether::localization
