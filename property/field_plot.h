#pragma once
// A picture of a mapped field for people: the mean (colour) with the readings as dots coloured
// on the same scale, beside the standard deviation (grey, white = largest), scale bars below.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "property/field_grid.h"

namespace tether::property {

cv::Mat fieldPlot(const FieldGrid& grid, const std::vector<FieldSample>& samples,
                  int pixels_per_cell = 4);
// Writes fieldPlot as PNG; throws std::runtime_error if it cannot.
void saveFieldPlot(const FieldGrid& grid, const std::vector<FieldSample>& samples,
                   const std::string& png_path);

}  // namespace tether::property
