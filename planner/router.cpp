#include "planner/router.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace tether::planner {

using Eigen::Vector2d;

namespace {

constexpr double kStandReach = 1.0;  // m: where the explorer stands, its way out reaches this far

// Free-space grid of one room for via-point paths (8-connected A*).
struct RouteGrid {
  Vector2d origin;
  double res;
  int nx, ny;
  std::vector<char> free;
  Vector2d center(int i, int j) const {
    return origin + Vector2d((i + 0.5) * res, (j + 0.5) * res);
  }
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
std::vector<Vector2d> viaPath(const RouteGrid& g, const Vector2d& a, const Vector2d& b,
                              const MoveOk& ok) {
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

template <typename FreeFn>
RouteGrid makeGrid(const Vector2d& lo, const Vector2d& hi, double res, const FreeFn& isFree) {
  RouteGrid g;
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

}  // namespace

double routingResolution(const CoverageParams& p) {
  // Fine enough for the narrow ways a grid of the floor leaves (5 cm: the grid's own cells).
  return std::max(0.05, std::min(p.spacing / 4.0, 0.25 * p.clearance));
}

struct Router::Grid : RouteGrid {
  explicit Grid(RouteGrid g) : RouteGrid(std::move(g)) {}
};

Router::Router(const FloorMap& map, const common::Pose2& station, const CoverageParams& p,
               const PointTest& free_here)
    : map_(map), station_(station), p_(p), free_here_(free_here) {
  const auto [lo, hi] = map.bounds();
  const double res = routingResolution(p);
  free_ = std::make_shared<Grid>(makeGrid(lo, hi, res, free_here));
  tracked_ = std::make_shared<Grid>(
      makeGrid(lo, hi, res, [&](const Vector2d& q) { return free_here(q) && visible(q); }));
}

bool Router::visible(const Vector2d& q) const {
  return visibilityProblem(map_, station_, q, p_).empty();
}

bool Router::freeMove(const Vector2d& a, const Vector2d& b) const {
  return map_.segmentFree(a, b, p_.clearance);
}

bool Router::trackedMove(const Vector2d& a, const Vector2d& b) const {
  if (!freeMove(a, b)) return false;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
  for (int k = 0; k <= n; ++k) {
    if (!visible(a + (b - a) * (double(k) / n))) return false;
  }
  return true;
}

bool Router::seenFree(const Vector2d& a, const Vector2d& b) const {
  if (!map_.lineOfSight(a, b)) return false;
  if (!map_.grid) return true;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.025)));
  for (int k = 1; k <= n; ++k)
    if (!map_.grid->free(a + (b - a) * (double(k) / n))) return false;
  return true;
}

PointTest Router::reachableFrom(const Vector2d& a) const {
  // A fine grid of its own: narrow passages (between the base and a wall) must not vanish.
  const auto [lo, hi] = map_.bounds();
  auto g = std::make_shared<RouteGrid>(makeGrid(lo, hi, 0.05, free_here_));
  auto comp = std::make_shared<std::vector<char>>(g->free.size(), 0);
  // Seeds: cells within a metre that a can drive to straight over floor seen free. (Where the
  // explorer stands it is within the clearance of the floor its own target hides from the
  // laser; that floor lies behind it, not on its way.)
  std::vector<int> open;
  int ai = 0, aj = 0;
  g->cell(a, ai, aj);
  const int reach = static_cast<int>(std::ceil(kStandReach / g->res));
  for (int dj = -reach; dj <= reach; ++dj) {
    for (int di = -reach; di <= reach; ++di) {
      const int i = ai + di, j = aj + dj;
      if (i < 0 || j < 0 || i >= g->nx || j >= g->ny || !g->free[g->index(i, j)]) continue;
      if ((g->center(i, j) - a).norm() > kStandReach || !seenFree(a, g->center(i, j))) continue;
      (*comp)[g->index(i, j)] = 1;
      open.push_back(g->index(i, j));
    }
  }
  while (!open.empty()) {
    const int c = open.back();
    open.pop_back();
    const int ci = c % g->nx, cj = c / g->nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int i = ci + di, j = cj + dj;
        if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= g->nx || j >= g->ny) continue;
        const int k = g->index(i, j);
        if (!g->free[k] || (*comp)[k]) continue;
        if (di != 0 && dj != 0 &&
            (!g->free[g->index(ci + di, cj)] || !g->free[g->index(ci, cj + dj)]))
          continue;  // no corner cutting
        (*comp)[k] = 1;
        open.push_back(k);
      }
    }
  }
  return [g, comp](const Vector2d& q) {
    int i = 0, j = 0;
    return g->cell(q, i, j) && (*comp)[g->index(i, j)];
  };
}

std::optional<std::vector<Vector2d>> Router::way(const Vector2d& a, const Vector2d& b) const {
  if (trackedMove(a, b)) return std::vector<Vector2d>{};
  auto t = viaPath(*tracked_, a, b,
                   [&](const Vector2d& u, const Vector2d& v) { return trackedMove(u, v); });
  if (!t.empty()) return t;
  if (freeMove(a, b)) return std::vector<Vector2d>{};
  auto f =
      viaPath(*free_, a, b, [&](const Vector2d& u, const Vector2d& v) { return freeMove(u, v); });
  if (!f.empty()) return f;
  return std::nullopt;
}

std::optional<std::vector<Vector2d>> Router::wayFromStand(const Vector2d& a,
                                                          const Vector2d& b) const {
  if (auto w = way(a, b)) return w;
  // Free cells within reach, nearest first, that a can leave for straight.
  const RouteGrid& g = *free_;
  std::vector<std::pair<double, Vector2d>> exits;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Vector2d c = g.center(i, j);
      const double d = (c - a).norm();
      if (g.free[g.index(i, j)] && d <= kStandReach) exits.push_back({d, c});
    }
  }
  std::sort(exits.begin(), exits.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  constexpr int kTries = 12;  // the nearest exits seen free; a farther one is no better start
  int tried = 0;
  for (const auto& [d, c] : exits) {
    if (!seenFree(a, c)) continue;
    if (auto w = way(c, b)) {
      w->insert(w->begin(), c);
      return w;
    }
    if (++tried == kTries) break;
  }
  return std::nullopt;
}

}  // namespace tether::planner
