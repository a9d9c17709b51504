#include "planner/coverage_plan.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>

#include "common/angle.h"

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

std::string visibilityProblem(const FloorMap& map, const common::Pose2& station,
                              const Vector2d& p, const CoverageParams& params) {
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


// Free-space grid of one room for via-point paths (8-connected A*).
struct Grid {
  Vector2d origin;
  double res;
  int nx, ny;
  std::vector<char> free;
  Vector2d center(int i, int j) const { return origin + Vector2d((i + 0.5) * res, (j + 0.5) * res); }
  int index(int i, int j) const { return j * nx + i; }
  bool cell(const Vector2d& p, int& i, int& j) const {
    i = static_cast<int>(std::floor((p.x() - origin.x()) / res));
    j = static_cast<int>(std::floor((p.y() - origin.y()) / res));
    return i >= 0 && j >= 0 && i < nx && j < ny;
  }
};

using MoveOk = std::function<bool(const Vector2d&, const Vector2d&)>;

// A path of free grid cells from a to b, shortcut by straight moves that `ok` allows; empty if
// none. The returned points exclude a and b.
std::vector<Vector2d> viaPath(const Grid& g, const Vector2d& a, const Vector2d& b, const MoveOk& ok) {
  int ai = 0, aj = 0, bi = 0, bj = 0;
  if (!g.cell(a, ai, aj) || !g.cell(b, bi, bj)) return {};
  // Nearest free cells to a and b that a and b can reach straight.
  auto nearestFree = [&](const Vector2d& p, int i0, int j0, int& oi, int& oj) {
    double best = std::numeric_limits<double>::infinity();
    for (int dj = -2; dj <= 2; ++dj) {
      for (int di = -2; di <= 2; ++di) {
        const int i = i0 + di, j = j0 + dj;
        if (i < 0 || j < 0 || i >= g.nx || j >= g.ny || !g.free[g.index(i, j)]) continue;
        const double d = (g.center(i, j) - p).norm();
        if (d < best && ok(p, g.center(i, j))) {
          best = d;
          oi = i;
          oj = j;
        }
      }
    }
    return std::isfinite(best);
  };
  int si = 0, sj = 0, ti = 0, tj = 0;
  if (!nearestFree(a, ai, aj, si, sj) || !nearestFree(b, bi, bj, ti, tj)) return {};
  const int n = g.nx * g.ny;
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = g.index(si, sj), goal = g.index(ti, tj);
  cost[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [f, c] = open.top();
    open.pop();
    if (c == goal) break;
    const int ci = c % g.nx, cj = c / g.nx;
    const double gc = cost[c];
    if (f - (g.center(ci, cj) - g.center(ti, tj)).norm() > gc + 1e-9) continue;  // stale
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int i = ci + di, j = cj + dj;
        if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
        const int k = g.index(i, j);
        if (!g.free[k]) continue;
        if (di != 0 && dj != 0 && (!g.free[g.index(ci + di, cj)] || !g.free[g.index(ci, cj + dj)]))
          continue;  // no corner cutting
        const double nc = gc + g.res * std::hypot(di, dj);
        if (nc < cost[k]) {
          cost[k] = nc;
          parent[k] = c;
          open.push({nc + (g.center(i, j) - g.center(ti, tj)).norm(), k});
        }
      }
    }
  }
  if (!std::isfinite(cost[goal])) return {};
  std::vector<Vector2d> cells;
  for (int c = goal; c != -1; c = parent[c]) cells.push_back(g.center(c % g.nx, c / g.nx));
  std::reverse(cells.begin(), cells.end());
  // Shortcut: from the current point jump to the farthest cell reachable straight.
  std::vector<Vector2d> out;
  Vector2d cur = a;
  size_t k = 0;
  while (!ok(cur, b) && k < cells.size()) {
    size_t best = k;
    for (size_t m = cells.size(); m-- > k;) {
      if (ok(cur, cells[m])) {
        best = m;
        break;
      }
    }
    cur = cells[best];
    out.push_back(cur);
    k = best + 1;
  }
  return out;
}

double gridResolution(const CoverageParams& p) {
  return std::max(0.05, std::min(p.spacing / 2.0, 0.5 * p.clearance + 0.05));
}

template <typename FreeFn>
Grid makeGrid(const Vector2d& lo, const Vector2d& hi, double res, const FreeFn& isFree) {
  Grid g;
  g.res = res;
  g.origin = lo;
  g.nx = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / g.res)));
  g.ny = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / g.res)));
  g.free.assign(g.nx * g.ny, 0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) g.free[g.index(i, j)] = isFree(g.center(i, j));
  }
  return g;
}

// Ways between points of one leg: kept in the tracker's view of the leg's station where the
// free space allows (losing the tracker mid-way stops the explorer), merely free otherwise.
class Router {
 public:
  Router(const FloorMap& map, const common::Pose2& station, const CoverageParams& p,
         const std::function<bool(const Vector2d&)>& free_here)
      : map_(map), station_(station), p_(p) {
    const auto [lo, hi] = map.bounds();
    free_ = makeGrid(lo, hi, gridResolution(p), free_here);
    tracked_ = makeGrid(lo, hi, gridResolution(p),
                        [&](const Vector2d& q) { return free_here(q) && visible(q); });
  }
  bool freeMove(const Vector2d& a, const Vector2d& b) const {
    return map_.segmentFree(a, b, p_.clearance);
  }
  bool trackedMove(const Vector2d& a, const Vector2d& b) const {
    if (!freeMove(a, b)) return false;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int k = 0; k <= n; ++k) {
      if (!visible(a + (b - a) * (double(k) / n))) return false;
    }
    return true;
  }
  // Via-points from a to b (excluding both); nullopt when no free way exists.
  std::optional<std::vector<Vector2d>> way(const Vector2d& a, const Vector2d& b) const {
    if (trackedMove(a, b)) return std::vector<Vector2d>{};
    auto t = viaPath(tracked_, a, b, [&](const Vector2d& u, const Vector2d& v) { return trackedMove(u, v); });
    if (!t.empty()) return t;
    if (freeMove(a, b)) return std::vector<Vector2d>{};
    auto f = viaPath(free_, a, b, [&](const Vector2d& u, const Vector2d& v) { return freeMove(u, v); });
    if (!f.empty()) return f;
    return std::nullopt;
  }

 private:
  bool visible(const Vector2d& q) const { return visibilityProblem(map_, station_, q, p_).empty(); }
  const FloorMap& map_;
  common::Pose2 station_;
  CoverageParams p_;
  Grid free_, tracked_;
};

FloorMap withBaseAt(const FloorMap& map, const common::Pose2& station, double base_radius) {
  FloorMap m = map;
  if (base_radius > 0.0) m.keep_out.push_back({station.translation(), base_radius});
  return m;
}

// Moves the explorer into the next room before the base leaves its station (see the header):
// appends to `from` the way to a transfer point T and T itself, and prepends to `to` the way
// from T to its first waypoint. Without a usable T the legs stay as they are.
void addTransfer(const FloorMap& map, const CoverageParams& p, Leg& from, Leg& to) {
  if (from.waypoints.empty() || to.waypoints.empty()) return;
  const Vector2d start = from.waypoints.back().position;
  const Vector2d first = to.waypoints.front().position;
  const Vector2d s0 = from.base_station.translation(), s1 = to.base_station.translation();
  const int next_room = map.roomAt(first);
  const FloorMap old_map = withBaseAt(map, from.base_station, p.base_radius);
  const FloorMap new_map = withBaseAt(map, to.base_station, p.base_radius);
  // Out of the base's way (its body passes within base_radius of the straight drive s0 -> s1),
  // with room for it to stop short or overshoot.
  const double corridor = p.base_radius + p.clearance + 0.2;
  auto usable = [&](const Vector2d& q) {
    return map.roomAt(q) == next_room && old_map.isFree(q, p.clearance) &&
           new_map.isFree(q, p.clearance) && pointSegmentDistance(q, s0, s1) >= corridor &&
           visibilityProblem(map, from.base_station, q, p).empty() &&
           visibilityProblem(map, to.base_station, q, p).empty();
  };
  const auto [lo, hi] = map.bounds();
  const double res = gridResolution(p);
  std::vector<std::pair<double, Vector2d>> candidates;
  for (double y = lo.y() + 0.5 * res; y < hi.y(); y += res) {
    for (double x = lo.x() + 0.5 * res; x < hi.x(); x += res) {
      const Vector2d q(x, y);
      if (usable(q)) candidates.push_back({(q - start).norm() + (first - q).norm(), q});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  // The way there may use any room but must keep clear of the base at the old station.
  const Router there_router(old_map, from.base_station, p,
                            [&](const Vector2d& q) { return old_map.isFree(q, p.clearance); });
  const Router onwards_router(new_map, to.base_station, p, [&](const Vector2d& q) {
    return map.roomAt(q) == next_room && new_map.isFree(q, p.clearance);
  });
  constexpr size_t kTries = 40;
  for (size_t k = 0; k < std::min(kTries, candidates.size()); ++k) {
    const Vector2d t = candidates[k].second;
    const auto there = there_router.way(start, t);
    const auto onwards = onwards_router.way(t, first);
    if (!there || !onwards) continue;
    const int from_leg = from.waypoints.back().leg, to_leg = to.waypoints.front().leg;
    for (const Vector2d& v : *there) from.waypoints.push_back({0, from_leg, v, {}});
    from.waypoints.push_back({0, from_leg, t, {}});
    std::vector<Waypoint> ahead;
    for (const Vector2d& v : *onwards) ahead.push_back({0, to_leg, v, {}});
    to.waypoints.insert(to.waypoints.begin(), ahead.begin(), ahead.end());
    return;
  }
}

}  // namespace

Plan planCoverage(const FloorMap& map, const CoverageParams& p) {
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
  const double d = p.spacing;
  Plan plan;
  plan.world = map.name;
  plan.spacing = d;
  plan.headings = p.headings;
  int next_id = 0;
  for (size_t leg_index = 0; leg_index < map.rooms.size(); ++leg_index) {
    const Room& room = map.rooms[leg_index];
    const int leg_id = static_cast<int>(leg_index);
    Leg leg{room.name, room.base_station, {}};
    const FloorMap leg_map = withBaseAt(map, room.base_station, p.base_radius);
    // Free in this room (the first room containing a point owns it).
    auto freeHere = [&](const Vector2d& q) {
      return map.roomAt(q) == leg_id && leg_map.isFree(q, p.clearance);
    };
    Vector2d lo = Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& q : room.polygon) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    // Lane axis u along the longer side, v across.
    const int u = (hi.x() - lo.x()) >= (hi.y() - lo.y()) ? 0 : 1, v = 1 - u;
    const double fine = d / 8.0;
    auto point = [&](double cu, double cv) {
      Vector2d q;
      q(u) = cu;
      q(v) = cv;
      return q;
    };
    // The free extent across the lanes.
    double vlo = std::numeric_limits<double>::infinity(), vhi = -vlo;
    for (double cv = lo(v) + 0.5 * fine; cv < hi(v); cv += fine) {
      for (double cu = lo(u) + 0.5 * fine; cu < hi(u); cu += fine) {
        if (freeHere(point(cu, cv))) {
          vlo = std::min(vlo, cv);
          vhi = std::max(vhi, cv);
          break;
        }
      }
    }
    std::vector<Vector2d> captures;  // in boustrophedon order
    std::vector<double> forward;     // travel heading at each
    if (std::isfinite(vlo)) {
      const double ext = vhi - vlo;
      const int lanes = std::max(1, static_cast<int>(std::ceil(ext / d - 1e-9)));
      for (int k = 0; k < lanes; ++k) {
        const double cv = lanes == 1 ? 0.5 * (vlo + vhi) : vlo + (k + 0.5) * ext / lanes;
        // Free intervals along the lane.
        std::vector<std::pair<double, double>> intervals;
        bool in = false;
        double start = 0.0, last = 0.0;
        for (double cu = lo(u) + 0.5 * fine; cu < hi(u); cu += fine) {
          const bool f = freeHere(point(cu, cv));
          if (f && !in) start = cu;
          if (f) last = cu;
          if (!f && in) intervals.push_back({start, last});
          in = f;
        }
        if (in) intervals.push_back({start, last});
        const bool reverse = k % 2 == 1;
        if (reverse) std::reverse(intervals.begin(), intervals.end());
        double heading = u == 0 ? (reverse ? common::kPi : 0.0)
                                : (reverse ? -0.5 * common::kPi : 0.5 * common::kPi);
        for (const auto& [a, b] : intervals) {
          const double len = b - a;
          const int n = std::max(1, static_cast<int>(std::ceil(len / d - 1e-9)));
          for (int m = 0; m < n; ++m) {
            const int mm = reverse ? n - 1 - m : m;
            const double cu = n == 1 ? 0.5 * (a + b) : a + (mm + 0.5) * len / n;
            captures.push_back(point(cu, cv));
            forward.push_back(heading);
          }
        }
      }
    }
    // Keep the visible ones; report the others.
    std::vector<Vector2d> kept;
    std::vector<double> kept_heading;
    for (size_t k = 0; k < captures.size(); ++k) {
      const std::string why = visibilityProblem(map, room.base_station, captures[k], p);
      if (why.empty()) {
        kept.push_back(captures[k]);
        kept_heading.push_back(forward[k]);
      } else {
        plan.dropped.push_back({leg_id, captures[k], why});
      }
    }
    // Fill: free, visible samples not yet within d/2 (both axes) of a capture waypoint; each
    // one found becomes a waypoint, inserted where it lengthens the route least.
    const double sample = d / 4.0;
    auto covered = [&](const Vector2d& q) {
      for (const auto& w : kept) {
        if ((w - q).cwiseAbs().maxCoeff() <= 0.5 * d + 1e-9) return true;
      }
      return false;
    };
    for (double y = lo.y() + 0.5 * sample; y < hi.y(); y += sample) {
      for (double x = lo.x() + 0.5 * sample; x < hi.x(); x += sample) {
        const Vector2d q(x, y);
        if (!freeHere(q) || !visibilityProblem(map, room.base_station, q, p).empty() ||
            covered(q)) {
          continue;
        }
        size_t best = kept.size();
        double best_cost = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k <= kept.size(); ++k) {
          double c = 0.0;
          if (k > 0) c += (kept[k - 1] - q).norm();
          if (k < kept.size()) c += (kept[k] - q).norm();
          if (k > 0 && k < kept.size()) c -= (kept[k] - kept[k - 1]).norm();
          if (c < best_cost) {
            best_cost = c;
            best = k;
          }
        }
        kept.insert(kept.begin() + best, q);
        kept_heading.insert(kept_heading.begin() + best,
                            best > 0 ? kept_heading[best - 1]
                                     : (kept_heading.size() > 1 ? kept_heading[1] : 0.0));
      }
    }
    // Route with via-points where the straight move is blocked.
    const Router router(leg_map, room.base_station, p, freeHere);
    for (size_t k = 0; k < kept.size(); ++k) {
      if (k > 0) {
        // No free way at all (an unreachable pocket) leaves the straight move.
        for (const Vector2d& via : router.way(kept[k - 1], kept[k]).value_or(std::vector<Vector2d>{})) {
          leg.waypoints.push_back({next_id++, leg_id, via, {}});
        }
      }
      Waypoint w{next_id++, leg_id, kept[k], {}};
      if (p.headings == 1) {
        w.headings.assign(1, kept_heading[k]);
      } else {
        w.headings = kFourHeadings;
      }
      leg.waypoints.push_back(std::move(w));
    }
    // "Forward" is the direction of travel: towards the next waypoint (the last looks on).
    if (p.headings == 1) {
      auto& wps = leg.waypoints;
      for (size_t k = 0; k < wps.size(); ++k) {
        if (!wps[k].isCapture() || wps.size() < 2) continue;
        const Vector2d dir = k + 1 < wps.size() ? wps[k + 1].position - wps[k].position
                                                : wps[k].position - wps[k - 1].position;
        if (dir.norm() > 1e-9) wps[k].headings.assign(1, std::atan2(dir.y(), dir.x()));
      }
    }
    plan.legs.push_back(std::move(leg));
  }
  if (p.explorer_start && !plan.legs.empty() && !plan.legs[0].waypoints.empty()) {
    Leg& first = plan.legs[0];
    const FloorMap leg_map = withBaseAt(map, first.base_station, p.base_radius);
    const Router router(leg_map, first.base_station, p,
                        [&](const Vector2d& q) { return leg_map.isFree(q, p.clearance); });
    // No way found (a start inside the base's margin) leaves the straight move.
    const auto way = router.way(*p.explorer_start, first.waypoints.front().position);
    std::vector<Waypoint> vias;
    for (const Vector2d& v : way.value_or(std::vector<Vector2d>{})) vias.push_back({0, 0, v, {}});
    first.waypoints.insert(first.waypoints.begin(), vias.begin(), vias.end());
  }
  for (size_t k = 0; k + 1 < plan.legs.size(); ++k) addTransfer(map, p, plan.legs[k], plan.legs[k + 1]);
  int id = 0;
  for (auto& leg : plan.legs) {
    for (auto& w : leg.waypoints) w.id = id++;
  }
  return plan;
}

}  // namespace tether::planner
