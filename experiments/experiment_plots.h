#pragma once
// The experiments' figures. Top-down figures are drawn with OpenCV over the world's map
// (sim/top_down_map.h), as the paper's: Fig. 1.9b / 1.12a (tracker estimates 'o' and vision
// estimates 'x' joined by lines, one pair per test position) and Fig. 1.12b (the random walk:
// odometry triangles on a dashed line, tracker '+' on a solid line, vision 'o' on a dash-dotted
// line, the EKF fusion and the truth besides). Charts (error distributions, error per walk stop)
// go through gnuplot (session/gnuplot.h).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "experiments/experiment_positions.h"
#include "experiments/experiment_walk.h"
#include "sim/world.h"

namespace tether::experiments {

// Fig. 1.9b / 1.12a. `four_view`: also the fused four-view estimates (squares, lighter lines).
cv::Mat drawPositionsFigure(const sim::World& world, const std::vector<PositionTrial>& trials,
                            const std::string& title, bool four_view);
// Fig. 1.12b.
cv::Mat drawWalkFigure(const sim::World& world, const WalkResult& walk, const std::string& title);
// Where the map can localize: one top-down panel per viewing direction of the map, each floor
// cell (cell_m) of the mapped area coloured by the landmarks the localizer expects in view there
// (MapLocalizer::expectedInView; red under 5: a view there will be rejected), side by side.
cv::Mat drawMapCoverage(const sim::World& world, const localization::MapLocalizer& localizer,
                        double cell_m = 0.1);

// Cumulative distribution of the position errors (cm) of each estimate against the truth.
// Returns false with *error set if gnuplot failed.
bool plotPositionErrorCdf(const std::vector<PositionTrial>& trials, const std::string& png,
                          std::string* error);
// Position error against the truth at each stop of the walk, per estimate.
bool plotWalkErrors(const WalkResult& walk, const std::string& png, std::string* error);

}  // namespace tether::experiments
