#include "localization/same_place_views.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::localization {

SamePlaceViews::SamePlaceViews(SamePlaceViewsParams p) : p_(p) {
  if (!(p_.max_shift_m >= 0.0) || !(p_.max_age_s > 0.0) || p_.max_views < 1 ||
      !(p_.same_direction_rad >= 0.0)) {
    throw std::invalid_argument(
        "SamePlaceViews: max_shift_m >= 0, max_age_s > 0, max_views >= 1 and "
        "same_direction_rad >= 0 expected, got " +
        std::to_string(p_.max_shift_m) + ", " + std::to_string(p_.max_age_s) + ", " +
        std::to_string(p_.max_views) + ", " + std::to_string(p_.same_direction_rad));
  }
}

std::vector<LocalizationView> SamePlaceViews::add(int64_t utime, const cv::Mat& image,
                                                  const common::Pose2& odometry) {
  if (image.empty()) throw std::invalid_argument("SamePlaceViews::add: empty image");
  if (!kept_.empty() && utime < kept_.back().utime) {
    throw std::invalid_argument("SamePlaceViews::add: image time " + std::to_string(utime) +
                                " us is before the previous image's (" +
                                std::to_string(kept_.back().utime) + " us)");
  }
  // Keep the earlier images of this place, newest first, one per direction.
  auto sameDirection = [&](double a, double b) {
    return std::abs(common::angleDiff(a, b)) < p_.same_direction_rad;
  };
  std::vector<Kept> same;
  for (auto k = kept_.rbegin(); k != kept_.rend(); ++k) {
    if ((k->odometry.translation() - odometry.translation()).norm() > p_.max_shift_m) continue;
    if (static_cast<double>(utime - k->utime) * 1e-6 > p_.max_age_s) continue;
    bool superseded = sameDirection(k->odometry.theta, odometry.theta);
    for (const Kept& newer : same)
      superseded = superseded || sameDirection(k->odometry.theta, newer.odometry.theta);
    if (superseded) continue;
    same.push_back(*k);
    if (static_cast<int>(same.size()) + 1 >= p_.max_views) break;
  }
  std::vector<LocalizationView> views{{image, 0.0}};
  for (const Kept& k : same)
    views.push_back({k.image, common::angleDiff(k.odometry.theta, odometry.theta)});
  // What is kept for the next image: this place's images, oldest first, then the new one.
  kept_.assign(same.rbegin(), same.rend());
  kept_.push_back({utime, image.clone(), odometry});
  return views;
}

}  // namespace tether::localization
