#pragma once
// A robot's dead-reckoned odometry poses of an MRCLAM dataset, at any time: the noise estimate
// and the evaluation both read the odometry between its samples.

#include <algorithm>
#include <cstdint>
#include <iterator>
#include <vector>

#include "common/pose2.h"
#include "datasets/mrclam_dataset.h"
#include "fusion/pose_ekf.h"

namespace tether::datasets {

// A robot's dead-reckoned odometry poses (own frame) with interpolation at any time.
struct OdometryTrack {
  std::vector<TimedPose> poses;
  common::Pose2 at(int64_t t) const {
    if (poses.empty()) return common::Pose2();
    if (t <= poses.front().utime) return poses.front().pose;
    if (t >= poses.back().utime) return poses.back().pose;
    auto it = std::lower_bound(poses.begin(), poses.end(), t,
                               [](const TimedPose& p, int64_t u) { return p.utime < u; });
    if (it->utime == t) return it->pose;
    const auto& a = *std::prev(it);
    return fusion::interpolatePose(a.pose, it->pose,
                                   double(t - a.utime) / double(it->utime - a.utime));
  }
};

}  // namespace tether::datasets
