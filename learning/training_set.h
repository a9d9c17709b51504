#pragma once
// Training images with the poses to learn from, read from a session directory or from a plain
// folder of images (formats in learning/README.md; LCM logs are read by tether-learn itself, as
// the library knows nothing of LCM), and their grouping by viewing direction.

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/camera_calibration.h"
#include "common/pose2.h"
#include "landmarks/camera_info.h"

namespace tether::learning {

class TrainingSetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TrainingImage {
  cv::Mat image;        // 8-bit grey
  common::Pose2 pose;   // the (fused, tracker-corrected) pose to learn from, world frame
  int heading_id = -1;  // capture heading index; -1 when unknown
  int64_t utime = 0;    // us, 0 when unknown
  std::string source;   // file name or log event, for messages
};

struct TrainingSet {
  std::vector<TrainingImage> images;
  landmarks::CameraInfo camera;  // intrinsics when the input states them (fx = 0 otherwise)
  // Set by undistortTrainingSet: the lens the images were undistorted with into `camera`
  // (learnMap records it in the map).
  std::optional<common::CameraCalibration> calibration;
};

// Undistorts every image with the calibration into its undistorted pinhole camera
// (common::undistortedIntrinsics, every pixel valid), which becomes set.camera. Throws
// TrainingSetError when an image is not of the calibration's size or the set is already
// undistorted.
void undistortTrainingSet(TrainingSet& set, const common::CameraCalibration& calibration);

// Progress while loading: (done, total).
using LoadProgress = std::function<void(size_t, size_t)>;

// DIR/captures/index.csv as the explorer writes it (columns named in the header; needs at least
// capture_id, heading_id, file, x, y, theta); image files relative to DIR/captures.
TrainingSet loadSessionDir(const std::string& dir, const LoadProgress& progress = {});
// DIR/poses.csv with header file,x,y,theta[,heading_id]; image files relative to DIR.
TrainingSet loadImagesDir(const std::string& dir, const LoadProgress& progress = {});

struct HeadingGroup {
  int heading_id = 0;
  double reference_theta = 0.0;  // circular mean of the members' headings, rad
  double max_deviation = 0.0;    // largest |theta - reference_theta| among members, rad
  std::vector<int> members;      // indices into the image list
};

// Groups by heading_id when every image has one and each id's images look one way (within
// 25°), otherwise by the nearest of `world_headings` equally spaced world headings (0,
// 2 pi / n, ...; the id is that index). Sorted by id.
std::vector<HeadingGroup> groupByHeading(const std::vector<TrainingImage>& images,
                                         int world_headings = 4);

}  // namespace tether::learning
