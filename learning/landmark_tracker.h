#pragma once
// Landmark tracking over the pose space (paper §1.5 step 3, Sim and Dudek). A prototype (an
// attention candidate of the bootstrap image) is followed from image to image in the order of
// pose-space adjacency: an image is tried once one of its k nearest pose-space neighbours holds
// a match; the landmark's position there is predicted from the matched images nearby (a weighted
// local linear fit of (u, v) over (x, y), which extrapolates the image motion outwards); the
// template is the patch at the match of the nearest matched neighbour; normalized correlation is
// maximized in a window around the prediction (wider while the fit is underdetermined, i.e. on
// the first steps away from the bootstrap image).
// Where the best correlation falls under the threshold (or the landmark would leave the image)
// the track stops: that image is not matched and the track does not grow through it.
//
// With the camera and the headings known (TrackingGeometry), a step whose local fit is
// underdetermined searches along the epipolar segment instead of the wide window: a static point
// seen at uv from pose k is, from pose j, on the image of the ray through uv, i.e. on the
// segment between its position at infinite depth and at min_depth_m (poses differ by a
// translation and a small turn, both known). Sideways steps of 25 cm move a feature 2 m ahead by
// 35 px, more than a wide window can take without false matches, but only along that segment.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "landmarks/camera_info.h"
#include "landmarks/tracking_params.h"

namespace tether::learning {

struct TrackObservation {
  int image = -1;            // index into the group's images
  Eigen::Vector2d uv;        // px, sub-pixel
  double correlation = 1.0;  // with the template it was matched against (1 for the prototype)
  double scale = 1.0;        // the template was resampled by this factor (depth ratio)
};

struct Track {
  int bootstrap = -1;  // image it starts from (index into the group's images)
  int prototype = -1;  // index of the bootstrap candidate it starts from
  std::vector<TrackObservation> observations;  // the first one is the bootstrap image
};

// The viewing geometry of a group's images, for the epipolar search.
struct TrackingGeometry {
  landmarks::CameraInfo camera;  // valid intrinsics
  std::vector<double> headings;  // rad, world frame, one per image
  double min_depth_m = 0.3;      // nearest a landmark can be to the camera
  double band_px = 3.0;          // half-width of the searched band around the segment
  bool scale_templates = false;  // resample templates by the depth ratio (see trackFeature)
};

// Where a point seen at `uv` by camera pose (xy_from, theta_from) can appear from (xy_to,
// theta_to): the segment between depth infinity (*far) and depth min_depth (*near), in px.
// Returns false when the whole ray is behind the new camera.
bool epipolarSegment(const Eigen::Vector2d& uv, const Eigen::Vector2d& xy_from, double theta_from,
                     const Eigen::Vector2d& xy_to, double theta_to,
                     const landmarks::CameraInfo& camera, double min_depth_m, Eigen::Vector2d* far,
                     Eigen::Vector2d* near);

// For each pose, every other pose within neighbour_radius median spacings (nearest first); the
// first `neighbours` of them are its growth neighbours.
std::vector<std::vector<int>> poseNeighbours(const std::vector<Eigen::Vector2d>& poses,
                                             const landmarks::TrackingParams& p);
// The training image nearest the centroid of the training poses.
int bootstrapIndex(const std::vector<Eigen::Vector2d>& poses);

// The (2h+1)^2 patch centred at a sub-pixel position (bilinear), 8-bit.
cv::Mat extractPatch(const cv::Mat& gray, const Eigen::Vector2d& uv, int half);
// The same patch as it appears `scale` times larger (a feature nearer by that factor): the
// (2h+1)^2 grid samples gray at uv + (grid - h) / scale (bilinear). scale > 0.
cv::Mat scaledPatch(const cv::Mat& gray, const Eigen::Vector2d& uv, int half, double scale);

// Follows the feature at `start_uv` of image `bootstrap` over all images. `images` are 8-bit grey
// of one size; `poses` the (x, y) the images were taken at; `neighbours` from poseNeighbours;
// `geometry` (optional) enables the epipolar search and the scaled templates: a feature's image
// scales with 1 / depth, and a 40 cm step towards a wall 0.9 m ahead enlarges it 1.7 times
// (below correlation 0.6 with the unscaled patch, 0.9 with the resampled one). On the epipolar
// segment each depth implies its ratio, so the segment is searched in pieces, each with its own
// scale; later steps take the ratio from the point where the matched rays intersect.
Track trackFeature(const std::vector<cv::Mat>& images, const std::vector<Eigen::Vector2d>& poses,
                   const std::vector<std::vector<int>>& neighbours, int bootstrap,
                   const Eigen::Vector2d& start_uv, const landmarks::TrackingParams& p,
                   const TrackingGeometry* geometry = nullptr);

}  // namespace tether::learning
