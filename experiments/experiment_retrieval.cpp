#include "experiments/experiment_retrieval.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::experiments {

NearestImageRetrieval::NearestImageRetrieval(const learning::TrainingSet& set,
                                             const RetrievalParams& params)
    : params_(params) {
  if (set.images.empty()) throw std::invalid_argument("NearestImageRetrieval: no training images");
  if (params_.thumb_width < 4) {
    throw std::invalid_argument("NearestImageRetrieval: thumb_width " +
                                std::to_string(params_.thumb_width) + " < 4");
  }
  size_ = set.images.front().image.size();
  const int tw = std::min(params_.thumb_width, size_.width);
  thumb_ = cv::Size(tw, std::max(1, static_cast<int>(std::lround(static_cast<double>(tw) *
                                                                 size_.height / size_.width))));
  bank_.create(static_cast<int>(set.images.size()), thumb_.area(), CV_32F);
  for (size_t i = 0; i < set.images.size(); ++i) {
    const auto& ti = set.images[i];
    if (ti.image.size() != size_) {
      throw std::invalid_argument("NearestImageRetrieval: training image '" + ti.source +
                                  "' is not " + std::to_string(size_.width) + "x" +
                                  std::to_string(size_.height));
    }
    thumbnail(ti.image).copyTo(bank_.row(static_cast<int>(i)));
    poses_.push_back(ti.pose);
  }
}

cv::Mat NearestImageRetrieval::thumbnail(const cv::Mat& image) const {
  cv::Mat small, f;
  cv::resize(image, small, thumb_, 0, 0, cv::INTER_AREA);
  small.convertTo(f, CV_32F);
  f = f.reshape(1, 1);
  f -= cv::mean(f)[0];
  const double norm = cv::norm(f);
  if (norm > 1e-6) f /= norm;
  return f;
}

RetrievalResult NearestImageRetrieval::query(const cv::Mat& image,
                                             std::optional<double> heading_hint) const {
  if (image.empty() || image.size() != size_ || image.type() != CV_8UC1) {
    throw std::invalid_argument("NearestImageRetrieval: query image must be 8-bit grey " +
                                std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }
  const cv::Mat q = thumbnail(image);
  cv::Mat scores = bank_ * q.t();  // one correlation per training image
  RetrievalResult best;
  for (int i = 0; i < scores.rows; ++i) {
    if (heading_hint &&
        std::abs(common::angleDiff(poses_[i].theta, *heading_hint)) > params_.heading_window) {
      continue;
    }
    const double c = scores.at<float>(i, 0);
    if (c > best.correlation) {
      best.correlation = c;
      best.index = i;
      best.pose = poses_[i];
    }
  }
  return best;
}

}  // namespace tether::experiments
