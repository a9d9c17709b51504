#pragma once
// A localization drawn over its image: where the final guided search looked for each landmark
// expected in view (its window), what it found there and what it missed, with the estimate and
// its verdict in a header line. For looking at one fix rather than reading its JSON
// (tether-localize --draw).

#include <opencv2/core.hpp>

#include "localization/map_localizer.h"

namespace tether::localization {

// `image`: the 8-bit grey (or BGR) image of view `view` of r. Returns a BGR image `scale` times
// as large: a yellow circle per search window, green dot and line from the prediction for a
// found landmark, red cross at the prediction for a missed one. Throws std::invalid_argument
// for an empty image or a scale under 1.
cv::Mat drawSightings(const cv::Mat& image, const LocalizationResult& r, int view = 0,
                      int scale = 2);

}  // namespace tether::localization
