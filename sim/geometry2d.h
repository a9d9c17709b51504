#pragma once
// Small 2-D primitives used by the world model, the laser and the renderer.

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <vector>

namespace tether::sim {

inline double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Distance from p to the segment a-b.
inline double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (p - a).dot(ab) / len2 : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return (a + t * ab - p).norm();
}

// Ray o + t d (t >= 0) against the segment a-b: t (in units of |d|) and, via s, the fraction
// along a-b (0 at a, 1 at b). Parallel rays miss.
inline std::optional<double> raySegment(const Eigen::Vector2d& o, const Eigen::Vector2d& d,
                                        const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                        double* s = nullptr) {
  const Eigen::Vector2d e = b - a;
  const double den = cross2(d, e);
  if (std::abs(den) < 1e-14) return std::nullopt;
  const Eigen::Vector2d ao = a - o;
  const double t = cross2(ao, e) / den;
  const double u = cross2(ao, d) / den;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  if (s) *s = u;
  return t;
}

// Do the closed segments p1-p2 and q1-q2 intersect?
inline bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                              const Eigen::Vector2d& q1, const Eigen::Vector2d& q2) {
  const Eigen::Vector2d r = p2 - p1, s = q2 - q1;
  const double den = cross2(r, s);
  const Eigen::Vector2d qp = q1 - p1;
  if (std::abs(den) < 1e-14) return false;  // parallel: treated as not crossing
  const double t = cross2(qp, s) / den, u = cross2(qp, r) / den;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

// Even-odd point-in-polygon.
inline bool pointInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// Twice the signed area (positive counter-clockwise).
inline double signedArea2(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    a += cross2(poly[j], poly[i]);
  return a;
}

}  // namespace tether::sim
