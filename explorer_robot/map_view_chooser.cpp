#include "explorer_robot/map_view_chooser.h"

#include <algorithm>
#include <cmath>

#include "common/angle.h"

namespace tether::explorer_robot {

ViewChooser mapViewChooser(std::shared_ptr<const localization::MapLocalizer> localizer,
                           int min_landmarks, int slack) {
  return [localizer, min_landmarks, slack](const common::Pose2& estimate,
                                           const std::vector<double>& view_headings,
                                           double goal_heading) {
    std::vector<int> counts;
    int most = 0;
    for (double h : view_headings) {
      counts.push_back(localizer->expectedInView(common::Pose2(estimate.x, estimate.y, h)));
      most = std::max(most, counts.back());
    }
    if (most < min_landmarks) return nearestViewHeading(view_headings, goal_heading);
    std::vector<double> good;
    for (size_t i = 0; i < view_headings.size(); ++i)
      if (counts[i] >= std::max(min_landmarks, most - slack)) good.push_back(view_headings[i]);
    return nearestViewHeading(good, goal_heading);
  };
}

}  // namespace tether::explorer_robot
