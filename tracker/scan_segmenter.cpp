#include "tracker/scan_segmenter.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_line.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace tether::tracker {

void fitLine(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d* centroid,
             Eigen::Vector2d* direction) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) S += (p - c) * (p - c).transpose();
  // Principal axis of the 2x2 scatter in closed form.
  const double a = 0.5 * std::atan2(2.0 * S(0, 1), S(0, 0) - S(1, 1));
  *centroid = c;
  *direction = Eigen::Vector2d(std::cos(a), std::sin(a));
}

std::vector<std::vector<int>> ScanSegmenter::clusters(const LaserScan& scan,
                                                      const std::vector<int>& order) const {
  std::vector<std::vector<int>> out;
  std::vector<int> cur;
  Eigen::Vector2d prev = Eigen::Vector2d::Zero();
  double prev_angle = 0.0;
  for (int idx : order) {
    if (!scan.valid(idx)) {
      if (!cur.empty()) out.push_back(std::move(cur));
      cur.clear();
      continue;
    }
    const Eigen::Vector2d p = scan.point(idx);
    if (!cur.empty()) {
      double dtheta = std::abs(scan.angles[idx] - prev_angle);
      if (dtheta > 3.14159265358979) dtheta = std::abs(dtheta - 2 * 3.14159265358979);
      const double limit =
          std::max(p_.jump_min, p_.jump_beams * dtheta * std::min(p.norm(), prev.norm()));
      if ((p - prev).norm() > limit) {
        out.push_back(std::move(cur));
        cur.clear();
      }
    }
    cur.push_back(idx);
    prev = p;
    prev_angle = scan.angles[idx];
  }
  if (!cur.empty()) out.push_back(std::move(cur));
  return out;
}

void ScanSegmenter::split(const std::vector<Eigen::Vector2d>& pts, int lo, int hi,
                          std::vector<std::pair<int, int>>* out) const {
  if (hi - lo + 1 < 3) {
    out->push_back({lo, hi});
    return;
  }
  const Eigen::Vector2d a = pts[lo], d = pts[hi] - pts[lo];
  const double len = d.norm();
  double best = -1.0;
  int k = -1;
  for (int i = lo + 1; i < hi; ++i) {
    const Eigen::Vector2d v = pts[i] - a;
    const double dist = len > 1e-9 ? std::abs(v.x() * d.y() - v.y() * d.x()) / len : v.norm();
    if (dist > best) {
      best = dist;
      k = i;
    }
  }
  if (best > p_.split_threshold) {
    split(pts, lo, k, out);
    split(pts, k, hi, out);
  } else {
    out->push_back({lo, hi});
  }
}

ScanSegment ScanSegmenter::fitSegment(const LaserScan& scan, const std::vector<int>& beams,
                                      const std::vector<Eigen::Vector2d>& pts) const {
  ScanSegment seg;
  std::vector<int> inl_beams = beams;
  std::vector<Eigen::Vector2d> inl = pts;
  const double chord = (pts.back() - pts.front()).norm();
  if (chord <= p_.max_fit_length && pts.size() >= 3) {
    // Sample consensus drops stray points (a beam grazing an edge) before the final fit. A
    // fresh model per segment with PCL's fixed seed keeps results independent of history.
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    cloud->points.reserve(pts.size());
    for (const auto& p : pts) cloud->points.emplace_back(p.x(), p.y(), 0.0f);
    cloud->width = static_cast<uint32_t>(cloud->points.size());
    cloud->height = 1;
    pcl::SampleConsensusModelLine<pcl::PointXYZ>::Ptr model(
        new pcl::SampleConsensusModelLine<pcl::PointXYZ>(cloud));
    pcl::RandomSampleConsensus<pcl::PointXYZ> sac(model, p_.sac_threshold);
    sac.setMaxIterations(p_.sac_iterations);
    if (sac.computeModel()) {
      pcl::Indices inliers;
      sac.getInliers(inliers);
      if (static_cast<int>(inliers.size()) >= p_.min_points) {
        std::sort(inliers.begin(), inliers.end());
        inl.clear();
        inl_beams.clear();
        for (int i : inliers) {
          inl.push_back(pts[i]);
          inl_beams.push_back(beams[i]);
        }
      }
    }
    seg.fitted = true;
  }
  fitLine(inl, &seg.centroid, &seg.direction);
  if ((inl.back() - inl.front()).dot(seg.direction) < 0) seg.direction = -seg.direction;
  seg.t_min = 1e300;
  seg.t_max = -1e300;
  double ss = 0.0;
  const Eigen::Vector2d n(-seg.direction.y(), seg.direction.x());
  for (const auto& p : inl) {
    const double t = (p - seg.centroid).dot(seg.direction);
    seg.t_min = std::min(seg.t_min, t);
    seg.t_max = std::max(seg.t_max, t);
    const double e = (p - seg.centroid).dot(n);
    ss += e * e;
  }
  seg.rms = std::sqrt(ss / inl.size());
  seg.beams = std::move(inl_beams);
  (void)scan;
  return seg;
}

std::vector<ScanSegment> ScanSegmenter::segments(const LaserScan& scan,
                                                 const std::vector<int>& order) const {
  std::vector<ScanSegment> out;
  std::vector<Eigen::Vector2d> pts;
  std::vector<std::pair<int, int>> pieces;
  for (const auto& cl : clusters(scan, order)) {
    if (static_cast<int>(cl.size()) < p_.min_points) continue;
    pts.clear();
    for (int idx : cl) pts.push_back(scan.point(idx));
    pieces.clear();
    split(pts, 0, static_cast<int>(pts.size()) - 1, &pieces);
    for (const auto& [lo, hi] : pieces) {
      if (hi - lo + 1 < p_.min_points) continue;
      std::vector<int> beams(cl.begin() + lo, cl.begin() + hi + 1);
      std::vector<Eigen::Vector2d> sp(pts.begin() + lo, pts.begin() + hi + 1);
      out.push_back(fitSegment(scan, beams, sp));
    }
  }
  return out;
}

}  // namespace tether::tracker
