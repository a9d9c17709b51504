#pragma once
// How much of a view has anything to match: the share of its pixels on a visible edge. A view of
// a blank wall (or of a wall's plain band) has next to none, and no map, however dense, gives it
// a landmark; a rejection there is the image's, not the map's or the localizer's.

#include <opencv2/core.hpp>

namespace tether::localization {

// The share (0..1) of the pixels of `edges` (the attention operator's edge map: Sobel gradient
// magnitude of the image scaled to [0, 1], landmarks/attention.h) that reach `min_gradient`.
// Throws std::invalid_argument for an empty or non-CV_32F map or a negative threshold.
double texturedFraction(const cv::Mat& edges, double min_gradient);

}  // namespace tether::localization
