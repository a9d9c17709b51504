#include "localization/localizer_optimiser.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>

namespace tether::localization {
namespace {

// The optimiser's objective: minus the log posterior, remembering the best point seen.
struct Objective {
  const PosePosterior* posterior = nullptr;
  double extra_sigma = 0.0;
  double best = std::numeric_limits<double>::infinity();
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

}  // namespace

Eigen::Vector3d optimisePose(const PosePosterior& post, const Eigen::Vector3d& x,
                             const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                             double extra_sigma_px, int max_evaluations) {
  Objective o;
  o.posterior = &post;
  o.extra_sigma = extra_sigma_px;
  nlopt::opt opt(nlopt::LD_LBFGS, 3);
  opt.set_lower_bounds(std::vector<double>{lo(0), lo(1), lo(2)});
  opt.set_upper_bounds(std::vector<double>{hi(0), hi(1), hi(2)});
  opt.set_min_objective(objective, &o);
  opt.set_xtol_abs(std::vector<double>{1e-5, 1e-5, 1e-6});
  opt.set_ftol_abs(1e-4);  // nats: far below what separates two poses
  opt.set_maxeval(max_evaluations);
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

std::vector<Optimum> optimiseStarts(const SearchContext& ctx,
                                    const std::vector<GridStart>& starts) {
  const LocalizerParams& p = ctx.params;
  const SearchGrid& grid = ctx.grid;
  std::vector<Optimum> optima;
  for (const GridStart& s : starts) {
    Eigen::Vector3d lo, hi;
    ctx.boundsOf(s.h, &lo, &hi);
    Eigen::Vector3d x(grid.x0 + grid.step * s.cx, grid.y0 + grid.step * s.cy,
                      ctx.hyps[s.h].theta_center + s.t * ctx.step_t);
    const PosePosterior& post = *ctx.bottom_up[s.h].post;
    if (p.optimiser.anneal_sigma_px > 0.0)
      x = optimisePose(post, x, lo, hi, p.optimiser.anneal_sigma_px, p.optimiser.max_evaluations);
    x = optimisePose(post, x, lo, hi, 0.0, p.optimiser.max_evaluations);
    optima.push_back(
        {post.logPosterior(x) + post.observations().size() * std::log(ctx.area), s.h, x});
  }
  std::sort(optima.begin(), optima.end(),
            [](const Optimum& a, const Optimum& b) { return a.lp > b.lp; });
  return optima;
}

}  // namespace tether::localization
