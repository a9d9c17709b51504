#pragma once
// Where to look at a stop of the single-robot walk, from the map: the paper notes that prior
// pose information can "pre-select for matching only those landmarks that are a priori likely
// to be visible"; the robot can as well turn to the direction in which the map offers the most
// of them from where it believes it is (a blank wall ahead gives a rejected fix, a wall behind
// it may be full of landmarks).

#include <memory>

#include "explorer_robot/localization_walk.h"
#include "localization/map_localizer.h"

namespace tether::explorer_robot {

// The view heading with the most landmarks the localizer expects in view at the estimate
// (MapLocalizer::expectedInView); among those within `slack` of the most, the nearest to the
// goal's heading; the nearest to it when none has `min_landmarks`.
ViewChooser mapViewChooser(std::shared_ptr<const localization::MapLocalizer> localizer,
                           int min_landmarks = 5, int slack = 3);

}  // namespace tether::explorer_robot
