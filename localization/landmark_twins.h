#pragma once
// Landmarks that look alike from different places. A periodic texture (a picture tiled along a
// wall or a box) shows the same feature at the same image position from poses a period apart:
// a view there fits either place about equally, and which one the bottom-up matches propose is
// chance (tiny's west wall: views 1.2 m apart scored 41 and 35). For each landmark the twins
// are the other landmarks of its group with a template that correlates above min_correlation
// with one of its own, and the pose shift that puts the twin where the landmark's template was
// seen: f_twin(x_i + d) = uv_i (Gauss-Newton on the twin's model from the two templates' pose
// difference). The localizer verifies the estimate shifted by its found landmarks' twins, so
// that the other place competes in the ambiguity test.

#include <Eigen/Core>
#include <vector>

#include "landmarks/landmark_map.h"
#include "landmarks/landmark_predictor.h"

namespace tether::localization {

struct TwinParams {
  double min_correlation = 0.9;  // normalized correlation of two templates
  double min_shift_m = 0.15;     // nearer: the same place, not a twin
  double max_residual_px = 2.0;  // the shifted twin must land this near the template's point
  double max_support_m = 0.4;    // and the shifted pose this near the twin's training poses
};

struct TwinShift {
  int twin = -1;                                    // landmark index in the group
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();  // m: a pose p looks like p + shift
};

// Per landmark of the group, its twins (at most one shift per twin: that of the best-correlated
// template pair whose shift the twin's model reaches within its support). `predictors` are the
// group's, in landmark order.
std::vector<std::vector<TwinShift>> findTwins(
    const landmarks::HeadingMap& group, const std::vector<landmarks::LandmarkPredictor>& predictors,
    const TwinParams& params = {});

// The shifts most of `shifts` agree on: greedy clusters of radius `radius_m`, largest first,
// each with at least `min_votes` members (their mean). At most `max_shifts`.
std::vector<Eigen::Vector2d> consensusShifts(const std::vector<Eigen::Vector2d>& shifts,
                                             double radius_m, int min_votes, int max_shifts);

}  // namespace tether::localization
