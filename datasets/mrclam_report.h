#pragma once
// What tether-mrclam eval writes of an evaluation: the markdown report and the trajectory plot.

#include <string>

#include "datasets/mrclam_evaluation.h"

namespace tether::datasets {

// A markdown report: noise estimates, the per-robot table and the tether matrix.
std::string markdownReport(const MrclamEvalResult& r);

// Writes the plot robot's trajectories as a data file and a PNG via gnuplot (a subprocess);
// returns the PNG path. Throws if gnuplot fails.
std::string plotTrajectories(const MrclamEvalResult& r, const std::string& out_dir);

}  // namespace tether::datasets
