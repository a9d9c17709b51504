#pragma once
// Local features for the structure-based peer: SIFT (OpenCV 4.6's cv::SIFT) or ORB, with
// 8-bit descriptors in both cases (SIFT's are clamped to 0..255 by OpenCV anyway), so that a
// map stores one byte per descriptor element.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::features {

enum class DetectorType { kSift = 0, kOrb = 1 };

struct DetectorParams {
  DetectorType type = DetectorType::kSift;
  int max_features = 0;  // per image, strongest first; 0 = all (SIFT), 1000 (ORB)
  // SIFT: OpenCV's defaults are 0.04 / 10 / 1.6; a lower contrast threshold keeps weak
  // texture (tried in features/README.md).
  double sift_contrast_threshold = 0.04;
  double sift_edge_threshold = 10.0;
  double sift_sigma = 1.6;
  int orb_fast_threshold = 20;
};

std::string detectorName(DetectorType t);
// "sift" or "orb"; throws std::invalid_argument naming the value otherwise.
DetectorType parseDetectorType(const std::string& name);
// Bytes per descriptor: 128 (SIFT) or 32 (ORB).
int descriptorBytes(DetectorType t);

struct ImageFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U, one row per keypoint
};

// Detects and describes on an 8-bit grey image. Thread-safe (a detector per call).
ImageFeatures detectFeatures(const cv::Mat& gray, const DetectorParams& params);

}  // namespace tether::features
