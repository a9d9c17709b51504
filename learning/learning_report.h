#pragma once
// The learning report that tether-learn writes next to the map: report.json (counts per heading:
// candidates, tracked, kept; timings; every landmark's diagnostics), a histogram of the
// cross-validation errors, a mosaic of one tracked landmark's thumbnails laid out by pose
// (paper Fig. 1.5a), plots of that landmark's model, and coverage.png: per heading group, how many
// landmarks the localizer expects in view over the training area (where a view will be rejected).
// Plots are drawn by a gnuplot subprocess (pngcairo, else png); without gnuplot the report says so
// and keeps the rest.

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "learning/map_learner.h"
#include "learning/training_set.h"

namespace tether::learning {

// Counts and diagnostics as JSON (also what tether-bench reports).
nlohmann::json learningSummary(const LearnResult& result);
// Median over the kept landmarks of every observation's LOO error |e_i| (px); NaN if none.
double medianCvErrorPx(const LearnResult& result);

// Thumbnails (patch scaled by `scale`) of track `track_id` of `stats`, each placed at the pose it
// was seen from (x right, y up); poses without a match show as a dot. 8-bit BGR.
cv::Mat trackMosaic(const HeadingStats& stats, int track_id, const TrainingSet& set, int patch_half,
                    int scale = 3);

// Per heading group whose training images include at least 3 (and 5 %) that no tracked landmark
// sees: where they are, as a warning (the localizer will reject a view from there).
std::vector<std::string> blindSpotWarnings(const LearnResult& result, const TrainingSet& set);

struct ReportFiles {
  std::string json;
  std::vector<std::string> images;
  std::vector<std::string> warnings;  // blind spots, gnuplot missing
};

// Writes the report into `dir` (created). The landmark shown is the kept one with the most
// observations (or, if none was kept, the longest track). `provenance` (how the map was made:
// input, seed, the parameters given) is merged into report.json.
ReportFiles writeLearningReport(const LearnResult& result, const TrainingSet& set,
                                const std::string& dir, const std::string& map_file,
                                const nlohmann::json& provenance = nlohmann::json::object());

// The PNG terminal gnuplot offers ("pngcairo" or "png"); empty if gnuplot is missing.
std::string gnuplotPngTerminal();

}  // namespace tether::learning
