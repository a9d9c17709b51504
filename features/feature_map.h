#pragma once
// A structure-based map: 3-D points triangulated from tethered captures, each with one
// descriptor (the medoid of its views'), and what it was built with.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "features/camera_geometry.h"
#include "features/feature_detector.h"
#include "landmarks/camera_info.h"

namespace tether::features {

struct MapPoint {
  Eigen::Vector3d position;    // m, world frame (z above the floor, or above the mount height 0)
  double view_heading = 0.0;   // rad, circular mean of the headings it was seen from
  int views = 0;               // images it was triangulated from
  double reprojection_px = 0;  // rms over those views
};

struct FeatureMap {
  landmarks::CameraInfo camera;
  CameraMount mount;
  DetectorParams detector;
  std::vector<MapPoint> points;
  cv::Mat descriptors;         // CV_8U, points.size() x descriptorBytes(detector.type)
  double build_seconds = 0.0;  // recorded for reports
  int training_images = 0;
};

}  // namespace tether::features
