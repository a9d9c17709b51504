#include "features/feature_detector.h"

#include <opencv2/features2d.hpp>
#include <stdexcept>

namespace tether::features {

std::string detectorName(DetectorType t) { return t == DetectorType::kSift ? "sift" : "orb"; }

DetectorType parseDetectorType(const std::string& name) {
  if (name == "sift") return DetectorType::kSift;
  if (name == "orb") return DetectorType::kOrb;
  throw std::invalid_argument("detector '" + name + "': expected sift or orb");
}

int descriptorBytes(DetectorType t) { return t == DetectorType::kSift ? 128 : 32; }

ImageFeatures detectFeatures(const cv::Mat& gray, const DetectorParams& p) {
  if (gray.empty() || gray.type() != CV_8UC1)
    throw std::invalid_argument("detectFeatures: expected a non-empty 8-bit grey image");
  cv::Ptr<cv::Feature2D> det;
  if (p.type == DetectorType::kSift) {
    det = cv::SIFT::create(p.max_features, 3, p.sift_contrast_threshold, p.sift_edge_threshold,
                           p.sift_sigma, CV_8U);
  } else {
    det = cv::ORB::create(p.max_features > 0 ? p.max_features : 1000, 1.2f, 8, 31, 0, 2,
                          cv::ORB::HARRIS_SCORE, 31, p.orb_fast_threshold);
  }
  ImageFeatures f;
  det->detectAndCompute(gray, cv::noArray(), f.keypoints, f.descriptors);
  if (f.descriptors.empty()) f.descriptors.create(0, descriptorBytes(p.type), CV_8U);
  return f;
}

}  // namespace tether::features
