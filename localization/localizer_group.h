#pragma once
// What the localizer precomputes once per map (map_localizer.h): the coarse grid of positions
// the pose search starts from, and per heading group the matcher, the landmarks' fast
// predictors, their guided search radii, their twins and their predictions on that grid.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "landmarks/landmark_map.h"
#include "landmarks/landmark_predictor.h"
#include "localization/landmark_matcher.h"
#include "localization/landmark_twins.h"
#include "localization/localizer_params.h"

namespace tether::localization {

// One grid of positions over every group's bounds (the views of a multi-view fix share
// (x, y)); cell c is at column c % nx, row c / nx.
struct SearchGrid {
  double x0 = 0.0, y0 = 0.0, step = 0.1;  // origin and spacing (m)
  int nx = 1, ny = 1;

  // Over the map's pose bounds plus params.candidates.bounds_margin_m, centred on them.
  static SearchGrid over(const landmarks::LandmarkMap& map, const LocalizerParams& params);
  int cells() const { return nx * ny; }
  double cellX(int c) const { return x0 + step * (c % nx); }
  double cellY(int c) const { return y0 + step * (c / nx); }
};

struct LocalizerGroup {
  LandmarkMatcher matcher;
  std::vector<landmarks::LandmarkPredictor> predictors;
  std::vector<int> radius;                    // guided search radius per landmark (px)
  std::vector<std::vector<TwinShift>> twins;  // per landmark (landmark_twins.h)
  double support = 0.3;                       // m
  // Per landmark, per grid cell: the prediction at the reference heading as a normalised ray
  // ((u - cx) / fx, (v - cy) / fy, of float-precision pixels) and the log visibility.
  std::vector<double> ray_a, ray_b;
  std::vector<float> logv;
  // The training poses that saw any landmark (the models' centres), and which landmark each
  // saw (seen[l * poses + i]): how often a landmark was seen from near a pose.
  std::vector<Eigen::Vector2d> poses;
  std::vector<char> seen;

  // Everything above for heading group `h` of `map`.
  static LocalizerGroup build(const landmarks::HeadingMap& h, const landmarks::LandmarkMap& map,
                              const LocalizerParams& params, const SearchGrid& grid);

  // Fraction of the training poses within `support` of (x, y) that saw landmark l, for each
  // l (all zero when no training pose is that near).
  void seenFractions(double x, double y, std::vector<double>* out) const;
  // Landmark l's prediction at (x, y, theta) if it lies in the image (a patch's margin from
  // the border) and (x, y) is within its support.
  std::optional<Eigen::Vector2d> predictInImage(size_t l, double x, double y, double theta,
                                                const landmarks::CameraInfo& cam,
                                                int patch_half) const;
};

}  // namespace tether::localization
