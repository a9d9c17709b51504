#pragma once
// The nearest-neighbour image retrieval baseline: the pose of the training image most similar to
// the query by whole-image normalized correlation (images reduced to a small thumbnail first, so
// that a few pixels of sensor noise or a gain change do not matter and a query costs one dot
// product per training image). It knows nothing of landmarks: it can only answer with a pose it
// was trained at, so its error is bounded below by about half the training spacing.

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "common/pose2.h"
#include "learning/training_set.h"

namespace tether::experiments {

struct RetrievalParams {
  int thumb_width = 80;           // px; height keeps the aspect ratio
  double heading_window = 0.785;  // rad: with a heading hint, only training images this close
};

struct RetrievalResult {
  common::Pose2 pose;         // of the best training image
  double correlation = -1.0;  // its normalized correlation with the query, [-1, 1]
  int index = -1;             // into the training set (-1: no candidate)
};

class NearestImageRetrieval {
 public:
  // Throws std::invalid_argument for an empty set or images of different sizes.
  explicit NearestImageRetrieval(const learning::TrainingSet& set,
                                 const RetrievalParams& params = {});

  // The most similar training image (within heading_window of the hint, when given). Throws
  // std::invalid_argument for an image of another size than the training images.
  RetrievalResult query(const cv::Mat& image, std::optional<double> heading_hint = {}) const;
  size_t size() const { return poses_.size(); }

 private:
  cv::Mat thumbnail(const cv::Mat& image) const;  // 1 x N CV_32F, zero mean, unit norm

  RetrievalParams params_;
  cv::Size size_, thumb_;
  cv::Mat bank_;  // one thumbnail per row
  std::vector<common::Pose2> poses_;
};

}  // namespace tether::experiments
