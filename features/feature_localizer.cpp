#include "features/feature_localizer.h"

#include <opencv2/features2d.hpp>
#include <stdexcept>

#include "common/heap_retention.h"

namespace tether::features {

std::string solverName(Solver s) {
  switch (s) {
    case Solver::kPlanar:
      return "planar";
    case Solver::kPlanarAttitude:
      return "planar_attitude";
    case Solver::kP3p:
      break;
  }
  return "p3p";
}

Solver parseSolver(const std::string& name) {
  for (Solver s : {Solver::kPlanar, Solver::kPlanarAttitude, Solver::kP3p})
    if (name == solverName(s)) return s;
  throw std::invalid_argument("solver '" + name + "': expected planar, planar_attitude or p3p");
}

struct FeatureLocalizer::Index {
  cv::Ptr<cv::DescriptorMatcher> matcher;
};

FeatureLocalizer::FeatureLocalizer(FeatureMap map, const FeatureLocalizerParams& params)
    : map_(std::move(map)), params_(params), index_(std::make_unique<Index>()) {
  common::retainFreedHeap();  // as tether's localizer: each image's buffers are reused
  if (map_.points.size() < 4) {
    throw std::invalid_argument("FeatureLocalizer: the map has " +
                                std::to_string(map_.points.size()) + " points, needs 4 or more");
  }
  // SIFT: a FLANN k-d forest over float descriptors; ORB: brute force on Hamming distance.
  if (map_.detector.type == DetectorType::kSift) {
    cv::Mat f;
    map_.descriptors.convertTo(f, CV_32F);
    index_->matcher = cv::makePtr<cv::FlannBasedMatcher>(
        cv::makePtr<cv::flann::KDTreeIndexParams>(4), cv::makePtr<cv::flann::SearchParams>(64));
    index_->matcher->add(std::vector<cv::Mat>{f});
  } else {
    index_->matcher = cv::makePtr<cv::BFMatcher>(cv::NORM_HAMMING);
    index_->matcher->add(std::vector<cv::Mat>{map_.descriptors});
  }
  index_->matcher->train();
}

FeatureLocalizer::~FeatureLocalizer() = default;
FeatureLocalizer::FeatureLocalizer(FeatureLocalizer&&) noexcept = default;

FeatureFix FeatureLocalizer::localize(const cv::Mat& gray, std::optional<double> hint) const {
  if (gray.type() != CV_8UC1 || gray.cols != map_.camera.width || gray.rows != map_.camera.height)
    throw std::invalid_argument("image of " + std::to_string(gray.cols) + "x" +
                                std::to_string(gray.rows) + " (type " +
                                std::to_string(gray.type()) + "): the feature map's camera is " +
                                std::to_string(map_.camera.width) + "x" +
                                std::to_string(map_.camera.height) + " 8-bit grey");
  FeatureFix fix;
  const ImageFeatures f = detectFeatures(gray, map_.detector);
  fix.keypoints = static_cast<int>(f.keypoints.size());
  std::vector<Correspondence> cs;
  if (!f.keypoints.empty()) {
    cv::Mat q = f.descriptors;
    if (map_.detector.type == DetectorType::kSift) f.descriptors.convertTo(q, CV_32F);
    std::vector<std::vector<cv::DMatch>> knn;
    // The matcher's search is const in effect; OpenCV's interface is not.
    const_cast<cv::DescriptorMatcher&>(*index_->matcher).knnMatch(q, knn, 2);
    for (const auto& m : knn) {
      if (m.size() < 2 || m[0].distance > params_.ratio * m[1].distance) continue;
      const cv::Point2f& pt = f.keypoints[m[0].queryIdx].pt;
      cs.push_back({map_.points[m[0].trainIdx].position, {pt.x, pt.y}});
    }
  }
  fix.matches = static_cast<int>(cs.size());
  RansacParams rp;
  rp.iterations = params_.ransac_iterations;
  rp.inlier_px = params_.inlier_px;
  rp.seed = params_.seed;
  rp.heading_hint = hint;
  rp.heading_window_rad = params_.heading_window_rad;
  rp.estimate_attitude = params_.solver == Solver::kPlanarAttitude;
  const PoseSolution s = params_.solver != Solver::kP3p
                             ? solvePlanarRansac(cs, map_.mount, map_.camera, rp)
                             : solveP3pRansac(cs, map_.mount, map_.camera, rp);
  if (!s.ok) {
    fix.reason = "no pose: " + std::to_string(fix.matches) + " matches";
    return fix;
  }
  fix.pose = s.pose;
  fix.covariance = s.covariance;
  fix.inliers = static_cast<int>(s.inliers.size());
  fix.rms_px = s.rms_px;
  fix.six_dof = s.six_dof;
  if (fix.inliers < params_.min_inliers) {
    fix.reason = std::to_string(fix.inliers) + " inliers < min_inliers " +
                 std::to_string(params_.min_inliers);
  } else if (fix.rms_px > params_.max_rms_px) {
    fix.reason = "inlier rms " + std::to_string(fix.rms_px) + " px > max_rms_px " +
                 std::to_string(params_.max_rms_px);
  } else {
    fix.accepted = true;
  }
  return fix;
}

}  // namespace tether::features
