#include "planner/random_poses.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::planner {

std::vector<common::Pose2> randomFreePoses(const FloorMap& map, int n, double clearance,
                                           uint32_t seed) {
  if (n < 0) throw std::invalid_argument("randomFreePoses: n must be >= 0");
  std::mt19937 rng(seed);
  const auto [lo, hi] = map.bounds();
  if (!lo.allFinite() || !hi.allFinite()) {
    throw std::runtime_error("randomFreePoses: the floor '" + map.name + "' has no rooms");
  }
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  std::uniform_real_distribution<double> ut(-common::kPi, common::kPi);
  std::vector<common::Pose2> out;
  int64_t tries = 0;
  while (static_cast<int>(out.size()) < n) {
    if (++tries > 10000LL * std::max(n, 1)) {
      throw std::runtime_error("randomFreePoses: no free space with clearance " +
                               std::to_string(clearance) + " m in '" + map.name + "'");
    }
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double theta = ut(rng);  // drawn every try so the sequence depends only on the seed
    if (map.isFree(p, clearance)) out.emplace_back(p.x(), p.y(), theta);
  }
  return out;
}

std::vector<common::Pose2> randomWalk(const FloorMap& map, const common::Pose2& start, int steps,
                                      const RandomWalkParams& params, uint32_t seed,
                                      const StepAllowed& allowed) {
  if (!(params.step_max >= params.step_min && params.step_min > 0.0)) {
    throw std::invalid_argument("randomWalk: need 0 < step_min <= step_max");
  }
  if (!map.isFree(start.translation(), params.clearance)) {
    throw std::invalid_argument("randomWalk: the start pose is not in free space");
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> turn(-params.max_turn, params.max_turn);
  std::uniform_real_distribution<double> len(params.step_min, params.step_max);
  std::vector<common::Pose2> out;
  common::Pose2 cur = start;
  for (int s = 0; s < steps; ++s) {
    bool moved = false;
    for (int t = 0; t < params.tries_per_step && !moved; ++t) {
      const double heading = common::wrapAngle(cur.theta + turn(rng));
      const double l = len(rng);
      const Eigen::Vector2d to =
          cur.translation() + l * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      if (map.segmentFree(cur.translation(), to, params.clearance) &&
          (!allowed || allowed(cur.translation(), to))) {
        cur = common::Pose2(to.x(), to.y(), heading);
        moved = true;
      }
    }
    if (!moved) cur = common::Pose2(cur.x, cur.y, cur.theta + common::kPi);
    out.push_back(cur);
  }
  return out;
}

}  // namespace tether::planner
