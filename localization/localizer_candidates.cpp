#include "localization/localizer_candidates.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/angle.h"

namespace tether::localization {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Observation i's S^-1 on the grid (its covariance widened by the cell size) and the log of its
// Gaussian's normalization.
struct GridTerm {
  Eigen::Matrix2d si;
  double lnorm;
};

std::vector<GridTerm> gridTerms(const SearchContext& ctx, const BottomUpPosterior& b) {
  const LocalizerParams& p = ctx.params;
  const double var = p.likelihood.min_sigma_px * p.likelihood.min_sigma_px +
                     p.candidates.grid_sigma_px * p.candidates.grid_sigma_px;
  std::vector<GridTerm> terms(b.obs.size());
  for (size_t i = 0; i < b.obs.size(); ++i) {
    Eigen::Matrix2d S = b.obs[i].model->covariance();
    S.diagonal().array() += var;
    terms[i].si = S.inverse();
    terms[i].lnorm =
        std::log1p(-ctx.eps) - std::log(2.0 * common::kPi) - 0.5 * std::log(S.determinant());
  }
  return terms;
}

// Adds observation i's term at heading theta to every cell's score. Each term is the larger of
// its two mixture components, at most log 2 under the mixture: the grid only picks where to
// start.
void addObservation(const SearchContext& ctx, const BottomUpPosterior& b, size_t i,
                    const GridTerm& term, double theta, std::vector<double>* score) {
  const landmarks::CameraInfo& cam = ctx.map.camera;
  const int cells = ctx.grid.cells();
  const double log_out = std::log(ctx.eps / ctx.area);
  const LocalizerGroup& g = ctx.groups[b.sources[i].group];
  const size_t off = static_cast<size_t>(b.sources[i].landmark) * cells;
  const double* A = g.ray_a.data() + off;
  const double* B = g.ray_b.data() + off;
  const float* LV = g.logv.data() + off;
  // The turn from the observation's reference heading to its view's heading.
  const double d = common::angleDiff(theta + b.obs[i].heading_offset, b.sources[i].ref_theta);
  const double cs = std::cos(d), sn = std::sin(d);
  const double zx = b.obs[i].z.x(), zy = b.obs[i].z.y();
  const double s00 = 0.5 * term.si(0, 0), s01 = term.si(0, 1), s11 = 0.5 * term.si(1, 1);
  const double ln = term.lnorm;
  const double cx = cam.cx, cy = cam.cy, fx = cam.fx, fy = cam.fy;
  double* sc = score->data();
  // Branch-free (a point behind the camera selects log_out), so that the loop vectorizes.
  for (int c = 0; c < cells; ++c) {
    const double a = A[c], bb = B[c];
    const double den = cs - a * sn;
    const bool front = den > 1e-3;
    const double dd = front ? den : 1.0;
    const double ex = zx - (cx + fx * (a * cs + sn) / dd);
    const double ey = zy - (cy + fy * bb / dd);
    const double in = ln + LV[c] - (s00 * ex * ex + s01 * ex * ey + s11 * ey * ey);
    const double lg = (front & (in > log_out)) ? in : log_out;
    sc[c] += lg;
  }
}

// Every cell within hypothesis h's bounds at every sampled heading, scored, appended to `all`
// unless already start_gap under the best score so far, *top (which it raises).
void scoreHypothesis(const SearchContext& ctx, int h, std::vector<GridStart>* all, double* top) {
  const LocalizerParams& p = ctx.params;
  const SearchGrid& grid = ctx.grid;
  const BottomUpPosterior& b = ctx.bottom_up[h];
  if (b.obs.empty()) return;
  const int cells = grid.cells();
  const int kt = static_cast<int>(
      std::floor(p.candidates.heading_search_deg / p.candidates.heading_step_deg + 1e-9));
  const landmarks::PoseBounds& bounds = ctx.map.headings[ctx.hyps[h].g0].bounds;
  const double m = p.candidates.bounds_margin_m + 1e-9;
  const int n = static_cast<int>(b.obs.size());
  const std::vector<GridTerm> terms = gridTerms(ctx, b);
  std::vector<char> inside(cells, 0);
  for (int c = 0; c < cells; ++c) {
    const double x = grid.cellX(c), y = grid.cellY(c);
    inside[c] = x >= bounds.x_min - m && x <= bounds.x_max + m && y >= bounds.y_min - m &&
                y <= bounds.y_max + m;
  }
  std::vector<double> score(cells);
  for (int t = -kt; t <= kt; ++t) {
    const double theta = ctx.hyps[h].theta_center + t * ctx.step_t;
    std::fill(score.begin(), score.end(), n * std::log(ctx.area));
    // One observation at a time over all cells (contiguous tables).
    for (int i = 0; i < n; ++i) addObservation(ctx, b, i, terms[i], theta, &score);
    for (int c = 0; c < cells; ++c) {
      if (!inside[c]) continue;
      const int cx = c % grid.nx, cy = c / grid.nx;
      double sc = score[c];
      if (ctx.prior) {
        Eigen::Vector3d dx(grid.x0 + grid.step * cx - ctx.prior->mean(0),
                           grid.y0 + grid.step * cy - ctx.prior->mean(1),
                           common::angleDiff(theta, ctx.prior->mean(2)));
        sc -= 0.5 * dx.dot(ctx.prior->information * dx);
      }
      // Hypotheses hold different matches: they are compared by the ratio against "all
      // matches are outliers" (each match's density times the image area, the n log(area)
      // above), not by the raw density.
      *top = std::max(*top, sc);
      if (sc >= *top - p.optimiser.start_gap) all->push_back({sc, h, cx, cy, t});
    }
  }
}

}  // namespace

std::vector<GridStart> gridStarts(const SearchContext& ctx) {
  const LocalizerParams& p = ctx.params;
  std::vector<GridStart> all;
  double top = -kInf;
  for (size_t h = 0; h < ctx.hyps.size(); ++h)
    scoreHypothesis(ctx, static_cast<int>(h), &all, &top);
  // Only the cells within start_gap of the best can start an optimisation.
  if (!all.empty()) {
    all.erase(
        std::remove_if(all.begin(), all.end(),
                       [&](const GridStart& a) { return a.score < top - p.optimiser.start_gap; }),
        all.end());
  }
  // Best first, popped from a heap: only the few that become starts are ever ordered.
  const auto lower = [](const GridStart& a, const GridStart& b) { return a.score < b.score; };
  std::make_heap(all.begin(), all.end(), lower);
  std::vector<GridStart> starts;
  while (!all.empty()) {
    std::pop_heap(all.begin(), all.end(), lower);
    const GridStart s = all.back();
    all.pop_back();
    bool near = false;
    for (const GridStart& q : starts) {
      if (q.h == s.h && std::abs(q.cx - s.cx) <= 2 && std::abs(q.cy - s.cy) <= 2 &&
          std::abs(q.t - s.t) <= 2) {
        near = true;
        break;
      }
    }
    if (near) continue;
    starts.push_back(s);
    if (static_cast<int>(starts.size()) >= p.optimiser.starts) break;
  }
  return starts;
}

}  // namespace tether::localization
