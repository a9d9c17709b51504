#include "planner/coverage_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/angle.h"
#include "planner/router.h"

namespace tether::planner {

using Eigen::Vector2d;

int Plan::numWaypoints() const {
  int n = 0;
  for (const auto& l : legs) n += static_cast<int>(l.waypoints.size());
  return n;
}

int Plan::numCaptureWaypoints() const {
  int n = 0;
  for (const auto& l : legs) {
    for (const auto& w : l.waypoints) n += w.isCapture();
  }
  return n;
}

int Plan::numCaptures() const {
  int n = 0;
  for (const auto& l : legs) {
    for (const auto& w : l.waypoints) n += static_cast<int>(w.headings.size());
  }
  return n;
}

double Plan::pathLength() const {
  double d = 0.0;
  for (const auto& l : legs) {
    for (size_t k = 1; k < l.waypoints.size(); ++k) {
      d += (l.waypoints[k].position - l.waypoints[k - 1].position).norm();
    }
  }
  return d;
}

std::string visibilityProblem(const FloorMap& map, const common::Pose2& station, const Vector2d& p,
                              const CoverageParams& params) {
  const double r = (p - station.translation()).norm();
  if (r > params.tracker_range) return "out_of_range";
  if (r < params.min_range) return "too_close";
  if (!map.lineOfSight(station.translation(), p)) return "occluded";
  if (params.sight_margin > 0.0 && r > 0.0) {
    // The target has a width: a ray grazing an obstacle corner shows the tracker only part of it.
    const Vector2d dir = (p - station.translation()) / r;
    const Vector2d side = params.sight_margin * Vector2d(-dir.y(), dir.x());
    if (!map.lineOfSight(station.translation(), p + side) ||
        !map.lineOfSight(station.translation(), p - side)) {
      return "occluded";
    }
  }
  return "";
}

namespace {

// The capture headings of the four-heading plans: the world axes.
const std::vector<double> kFourHeadings{0.0, 0.5 * common::kPi, common::kPi, -0.5 * common::kPi};

void checkParams(const CoverageParams& p) {
  if (!(p.spacing > 0.0)) {
    throw std::invalid_argument("planCoverage: spacing must be > 0 m, got " +
                                std::to_string(p.spacing));
  }
  if (p.headings != 1 && p.headings != 4) {
    throw std::invalid_argument("planCoverage: headings must be 1 or 4, got " +
                                std::to_string(p.headings));
  }
  if (p.clearance < 0.0 || !(p.tracker_range > p.min_range)) {
    throw std::invalid_argument("planCoverage: need clearance >= 0 and tracker_range > min_range");
  }
}

FloorMap withBaseAt(const FloorMap& map, const common::Pose2& station, double base_radius) {
  FloorMap m = map;
  if (base_radius > 0.0) m.keep_out.push_back({station.translation(), base_radius});
  return m;
}

std::pair<Vector2d, Vector2d> polygonBounds(const Polygon& poly) {
  Vector2d lo = Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& q : poly) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return {lo, hi};
}

// Capture positions in boustrophedon order with the direction of travel at each.
struct LaneWaypoints {
  std::vector<Vector2d> positions;
  std::vector<double> forward;
};

// Lanes along the longer side u of [lo, hi], spaced <= d over the free extent across them (v);
// waypoints spaced <= d, spread evenly over each free interval of a lane.
LaneWaypoints laneWaypoints(const PointTest& free_here, const Vector2d& lo, const Vector2d& hi,
                            double d) {
  const int u = (hi.x() - lo.x()) >= (hi.y() - lo.y()) ? 0 : 1, v = 1 - u;
  const double fine = d / 8.0;
  auto point = [&](double cu, double cv) {
    Vector2d q;
    q(u) = cu;
    q(v) = cv;
    return q;
  };
  double vlo = std::numeric_limits<double>::infinity(), vhi = -vlo;
  for (double cv = lo(v) + 0.5 * fine; cv < hi(v); cv += fine) {
    for (double cu = lo(u) + 0.5 * fine; cu < hi(u); cu += fine) {
      if (free_here(point(cu, cv))) {
        vlo = std::min(vlo, cv);
        vhi = std::max(vhi, cv);
        break;
      }
    }
  }
  LaneWaypoints out;
  if (!std::isfinite(vlo)) return out;
  const double ext = vhi - vlo;
  const int lanes = std::max(1, static_cast<int>(std::ceil(ext / d - 1e-9)));
  for (int k = 0; k < lanes; ++k) {
    const double cv = lanes == 1 ? 0.5 * (vlo + vhi) : vlo + (k + 0.5) * ext / lanes;
    std::vector<std::pair<double, double>> intervals;  // free along the lane
    bool in = false;
    double start = 0.0, last = 0.0;
    for (double cu = lo(u) + 0.5 * fine; cu < hi(u); cu += fine) {
      const bool f = free_here(point(cu, cv));
      if (f && !in) start = cu;
      if (f) last = cu;
      if (!f && in) intervals.push_back({start, last});
      in = f;
    }
    if (in) intervals.push_back({start, last});
    const bool reverse = k % 2 == 1;
    if (reverse) std::reverse(intervals.begin(), intervals.end());
    const double heading =
        u == 0 ? (reverse ? common::kPi : 0.0) : (reverse ? -0.5 * common::kPi : 0.5 * common::kPi);
    for (const auto& [a, b] : intervals) {
      const double len = b - a;
      const int n = std::max(1, static_cast<int>(std::ceil(len / d - 1e-9)));
      for (int m = 0; m < n; ++m) {
        const int mm = reverse ? n - 1 - m : m;
        out.positions.push_back(point(n == 1 ? 0.5 * (a + b) : a + (mm + 0.5) * len / n, cv));
        out.forward.push_back(heading);
      }
    }
  }
  return out;
}

// Fill: free, visible samples not yet within d/2 (both axes) of a capture waypoint; each one
// found becomes a waypoint, inserted where it lengthens the route least.
void fillGaps(const PointTest& wanted, const Vector2d& lo, const Vector2d& hi, double d,
              LaneWaypoints& w) {
  const double sample = d / 4.0;
  auto covered = [&](const Vector2d& q) {
    for (const auto& c : w.positions) {
      if ((c - q).cwiseAbs().maxCoeff() <= 0.5 * d + 1e-9) return true;
    }
    return false;
  };
  for (double y = lo.y() + 0.5 * sample; y < hi.y(); y += sample) {
    for (double x = lo.x() + 0.5 * sample; x < hi.x(); x += sample) {
      const Vector2d q(x, y);
      if (!wanted(q) || covered(q)) continue;
      auto& pos = w.positions;
      size_t best = pos.size();
      double best_cost = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k <= pos.size(); ++k) {
        double c = 0.0;
        if (k > 0) c += (pos[k - 1] - q).norm();
        if (k < pos.size()) c += (pos[k] - q).norm();
        if (k > 0 && k < pos.size()) c -= (pos[k] - pos[k - 1]).norm();
        if (c < best_cost) {
          best_cost = c;
          best = k;
        }
      }
      const double heading =
          best > 0 ? w.forward[best - 1] : (w.forward.size() > 1 ? w.forward[1] : 0.0);
      pos.insert(pos.begin() + best, q);
      w.forward.insert(w.forward.begin() + best, heading);
    }
  }
}

// "Forward" is the direction of travel: towards the next waypoint (the last looks on).
void pointForward(std::vector<Waypoint>& wps) {
  for (size_t k = 0; k < wps.size(); ++k) {
    if (!wps[k].isCapture() || wps.size() < 2) continue;
    const Vector2d dir = k + 1 < wps.size() ? wps[k + 1].position - wps[k].position
                                            : wps[k].position - wps[k - 1].position;
    if (dir.norm() > 1e-9) wps[k].headings.assign(1, std::atan2(dir.y(), dir.x()));
  }
}

}  // namespace

Leg planLeg(const FloorMap& map, const LegSpec& spec, const CoverageParams& p,
            std::vector<DroppedWaypoint>* dropped) {
  checkParams(p);
  const double d = p.spacing;
  const FloorMap leg_map = withBaseAt(map, spec.base_station, p.base_radius);
  const PointTest free_here = [&](const Vector2d& q) {
    return (spec.area.empty() || pointInPolygon(q, spec.area)) &&
           !(spec.excluded && spec.excluded(q)) && leg_map.isFree(q, p.clearance);
  };
  auto hidden_why = [&](const Vector2d& q) {
    return visibilityProblem(map, spec.base_station, q, p);
  };
  const auto [lo, hi] = spec.area.empty() ? map.bounds() : polygonBounds(spec.area);
  LaneWaypoints lanes = laneWaypoints(free_here, lo, hi, d);
  // Routes go over the free floor of the area (also where earlier legs covered it); from the
  // start, only what the explorer can get to is planned.
  const Router router(leg_map, spec.base_station, p, [&](const Vector2d& q) {
    return (spec.area.empty() || pointInPolygon(q, spec.area)) && leg_map.isFree(q, p.clearance);
  });
  const PointTest reachable =
      spec.start ? router.reachableFrom(*spec.start) : [](const Vector2d&) { return true; };
  // Keep the visible, reachable ones; report the others.
  LaneWaypoints kept;
  for (size_t k = 0; k < lanes.positions.size(); ++k) {
    std::string why = hidden_why(lanes.positions[k]);
    if (why.empty() && !reachable(lanes.positions[k])) why = "unreachable";
    if (why.empty()) {
      kept.positions.push_back(lanes.positions[k]);
      kept.forward.push_back(lanes.forward[k]);
    } else if (dropped) {
      dropped->push_back({spec.index, lanes.positions[k], why});
    }
  }
  fillGaps([&](const Vector2d& q) { return free_here(q) && hidden_why(q).empty() && reachable(q); },
           lo, hi, d, kept);
  Leg leg{spec.name, spec.base_station, {}};
  // A waypoint with no way to it after all (the routing grid is coarser) is dropped.
  for (size_t k = 0; k < kept.positions.size(); ++k) {
    if (!leg.waypoints.empty()) {
      const auto way = router.way(leg.waypoints.back().position, kept.positions[k]);
      if (!way) {
        if (dropped) dropped->push_back({spec.index, kept.positions[k], "unreachable"});
        continue;
      }
      for (const Vector2d& via : *way) leg.waypoints.push_back({0, spec.index, via, {}});
    }
    Waypoint w{0, spec.index, kept.positions[k], {}};
    w.headings = p.headings == 1 ? std::vector<double>{kept.forward[k]} : kFourHeadings;
    leg.waypoints.push_back(std::move(w));
  }
  if (p.headings == 1) pointForward(leg.waypoints);
  if (spec.start && !leg.waypoints.empty()) {
    // The way from the start may use any free floor but keeps clear of the base.
    const Router start_router(leg_map, spec.base_station, p,
                              [&](const Vector2d& q) { return leg_map.isFree(q, p.clearance); });
    std::vector<Waypoint> vias;
    for (const Vector2d& v : start_router.wayFromStand(*spec.start, leg.waypoints.front().position)
                                 .value_or(std::vector<Vector2d>{})) {
      vias.push_back({0, spec.index, v, {}});
    }
    leg.waypoints.insert(leg.waypoints.begin(), vias.begin(), vias.end());
  }
  int id = spec.first_id;
  for (auto& w : leg.waypoints) w.id = id++;
  return leg;
}

std::optional<std::vector<Vector2d>> planTransfer(const FloorMap& map, const common::Pose2& from,
                                                  const common::Pose2& to, const Polygon& to_area,
                                                  const Vector2d& start, const CoverageParams& p) {
  checkParams(p);
  const Vector2d s0 = from.translation(), s1 = to.translation();
  const FloorMap old_map = withBaseAt(map, from, p.base_radius);
  const FloorMap new_map = withBaseAt(map, to, p.base_radius);
  // Out of the base's way (its body passes within base_radius of the straight drive s0 -> s1),
  // with room for it to stop short or overshoot.
  const double corridor = p.base_radius + p.clearance + 0.2;
  // Without an area, T lies beyond the next station as seen from this one: the next station
  // stands at a frontier (a doorway), the floor still to map lies beyond it, and the base
  // standing there must not cut the explorer off from it.
  const Vector2d ahead = s1 - s0;
  auto inNext = [&](const Vector2d& q) {
    return to_area.empty() ? (q - s0).dot(ahead) >= ahead.squaredNorm()
                           : pointInPolygon(q, to_area);
  };
  auto usable = [&](const Vector2d& q) {
    return inNext(q) && old_map.isFree(q, p.clearance) && new_map.isFree(q, p.clearance) &&
           pointSegmentDistance(q, s0, s1) >= corridor &&
           visibilityProblem(map, from, q, p).empty() && visibilityProblem(map, to, q, p).empty();
  };
  const auto [lo, hi] = map.bounds();
  const double res = routingResolution(p);
  std::vector<std::pair<double, Vector2d>> candidates;
  for (double y = lo.y() + 0.5 * res; y < hi.y(); y += res) {
    for (double x = lo.x() + 0.5 * res; x < hi.x(); x += res) {
      const Vector2d q(x, y);
      if (usable(q)) candidates.push_back({(q - start).norm() + (s1 - q).norm(), q});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // The way there may use any free floor but must keep clear of the base at the old station.
  const Router router(old_map, from, p,
                      [&](const Vector2d& q) { return old_map.isFree(q, p.clearance); });
  constexpr size_t kTries = 40;
  for (size_t k = 0; k < std::min(kTries, candidates.size()); ++k) {
    const Vector2d t = candidates[k].second;
    auto there = router.way(start, t);
    if (!there) continue;
    there->push_back(t);
    return there;
  }
  return std::nullopt;
}

Plan planCoverage(const FloorMap& map, const CoverageParams& p) {
  checkParams(p);
  Plan plan;
  plan.world = map.name;
  plan.spacing = p.spacing;
  plan.headings = p.headings;
  std::optional<Vector2d> start = p.explorer_start;
  int next_id = 0;
  for (size_t k = 0; k < map.rooms.size(); ++k) {
    const Room& room = map.rooms[k];
    LegSpec spec;
    spec.index = static_cast<int>(k);
    spec.name = room.name;
    spec.base_station = room.base_station;
    spec.area = room.polygon;
    spec.excluded = [&map, k](const Vector2d& q) { return map.roomAt(q) != static_cast<int>(k); };
    spec.start = start;
    spec.first_id = next_id;
    Leg leg = planLeg(map, spec, p, &plan.dropped);
    start.reset();
    if (k + 1 < map.rooms.size() && !leg.waypoints.empty()) {
      // Move ahead into the next room before the base relocates; without a usable transfer
      // point the next leg starts where this one ends.
      const Room& next = map.rooms[k + 1];
      if (const auto way = planTransfer(map, room.base_station, next.base_station, next.polygon,
                                        leg.waypoints.back().position, p)) {
        for (const Vector2d& v : *way) leg.waypoints.push_back({0, spec.index, v, {}});
        start = way->back();
      }
    }
    for (auto& w : leg.waypoints) w.id = next_id++;
    plan.legs.push_back(std::move(leg));
  }
  return plan;
}

}  // namespace tether::planner
