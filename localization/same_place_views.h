#pragma once
// The images a robot took standing at one place, for a multi-view fix: a robot whose view was
// rejected turns and looks again (explorer_robot/localization_walk.h), and the new image is
// localized together with the earlier ones of the same stop (MapLocalizer::localizeViews), as
// the paper suggests ("an observation from a different viewing direction would return an
// estimate with higher confidence"; four views fused: 0 of 93 rejected on exp2, one: 18).
// Where each image was taken comes from odometry: it tells whether the robot stayed put and by
// how much it turned between the images, which is all a multi-view fix needs. Only images no
// accepted fix has used yet are kept (see clear()).

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "common/pose2.h"
#include "localization/map_localizer.h"

namespace tether::localization {

struct SamePlaceViewsParams {
  double max_shift_m = 0.03;  // odometry moved at most this far since an earlier image ...
  double max_age_s = 120.0;   // ... taken at most this long before
  int max_views = 4;          // the new image and up to max_views - 1 earlier ones
  // An earlier image looking within this of a newer one's direction is superseded by it.
  double same_direction_rad = 0.35;
};

class SamePlaceViews {
 public:
  explicit SamePlaceViews(SamePlaceViewsParams p = {});

  // Adds an image taken at `utime` (us) with the robot's odometry pose then, and returns the
  // views to localize together: the new image first (heading offset 0), then the earlier images
  // taken at the same place, newest first, each with its heading relative to the new one.
  // Images of other places are forgotten. Throws std::invalid_argument on an empty image or a
  // time before the previous image's.
  std::vector<LocalizationView> add(int64_t utime, const cv::Mat& image,
                                    const common::Pose2& odometry);
  // Forgets every image (e.g. when no odometry pose is known for the next one). Call it too
  // when the fix of the views add() returned was accepted: that fix carries their information,
  // and an image used in two fixes would be counted twice by the filter that fuses them.
  void clear() { kept_.clear(); }
  std::size_t size() const { return kept_.size(); }

 private:
  struct Kept {
    int64_t utime = 0;
    cv::Mat image;
    common::Pose2 odometry;
  };
  SamePlaceViewsParams p_;
  std::vector<Kept> kept_;  // oldest first
};

}  // namespace tether::localization
