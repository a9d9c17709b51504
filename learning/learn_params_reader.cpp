#include "learning/learn_params_reader.h"

#include <stdexcept>

#include "common/param_reader.h"

namespace tether::learning {

LearnParams readLearnParams(const std::string& file, const LearnParams& defaults) {
  LearnParams p = defaults;
  common::ParamReader r = common::ParamReader::fromFile(file);
  common::ParamReader& a = r.child("attention");
  a.read("presmooth_sigma_px", p.attention.presmooth_sigma_px, 0.0, 20.0);
  a.read("density_radius_px", p.attention.density_radius_px, 1.0, 200.0);
  a.read("threshold_sigmas", p.attention.threshold_sigmas, -10.0, 10.0);
  a.read("min_separation_px", p.attention.min_separation_px, 1.0, 1000.0);
  a.read("border_px", p.attention.border_px, 0, 1000);
  a.read("max_candidates", p.attention.max_candidates, 0, 100000);
  common::ParamReader& t = r.child("tracking");
  t.read("patch_half", p.tracking.patch_half, 2, 40);
  t.read("search_radius", p.tracking.search_radius, 1, 100);
  t.read("wide_search_radius", p.tracking.wide_search_radius, 1, 200);
  t.read("min_correlation", p.tracking.min_correlation, -0.99, 0.999);
  t.read("neighbours", p.tracking.neighbours, 1, 100);
  t.read("neighbour_radius", p.tracking.neighbour_radius, 1.0, 100.0);
  t.read("max_prototypes", p.tracking.max_prototypes, 1, 100000);
  common::ParamReader& h = r.child("hyper");
  h.read("sigma_min_nn", p.hyper.sigma_min_nn, 1e-3, 100.0);
  h.read("sigma_max_extent", p.hyper.sigma_max_extent, 1e-3, 100.0);
  h.read("lambda_min", p.hyper.lambda_min, 1e-12, 1e6);
  h.read("lambda_max", p.hyper.lambda_max, 1e-12, 1e6);
  h.read("grid_sigma", p.hyper.grid_sigma, 1, 100);
  h.read("grid_lambda", p.hyper.grid_lambda, 1, 100);
  h.read("max_evals", p.hyper.max_evals, 0, 10000);
  h.read("max_points", p.hyper.max_points, 0, 100000);
  r.read("min_observations", p.min_observations, 4, 1 << 30);
  r.read("max_cv_rms_px", p.max_cv_rms_px, 1e-6, 1e6);
  r.read("max_cv_pose_m", p.max_cv_pose_m, 1e-6, 1e6);
  r.read("outlier_sigmas", p.outlier_sigmas, 0.0, 1e6);
  r.read("outlier_min_px", p.outlier_min_px, 0.0, 1e6);
  r.read("duplicate_px", p.duplicate_px, 0.0, 1e6);
  r.read("duplicate_model_px", p.duplicate_model_px, 0.0, 1e6);
  r.read("max_templates", p.max_templates, 1, 10000);
  r.read("template_spacing", p.template_spacing, 0.0, 1e6);
  r.read("max_self_similarity", p.max_self_similarity, -1.0, 1.0);
  r.read("max_bootstraps", p.max_bootstraps, 1, 10000);
  r.read("min_coverage", p.min_coverage, 0, 100000);
  r.read("derotate", p.derotate);
  r.read("level_images", p.level_images);
  r.read("attitude_sigma_spacings", p.attitude_sigma_spacings, 0.1, 100.0);
  r.read("attitude_lambda", p.attitude_lambda, 1e-9, 1e3);
  r.read("attitude_min_support", p.attitude_min_support, 3, 10000);
  r.read("attitude_min_median_px", p.attitude_min_median_px, 0.0, 100.0);
  r.read("epipolar_search", p.epipolar_search);
  r.read("scale_templates", p.scale_templates);
  int seed = static_cast<int>(p.seed);
  r.read("seed", seed, 0);
  p.seed = static_cast<uint64_t>(seed);
  r.finish();
  try {
    p.validate();  // ranges that relate two fields
  } catch (const std::invalid_argument& e) {
    throw common::ParamError(file + ": " + e.what());
  }
  return p;
}

}  // namespace tether::learning
