#pragma once
// Splits an ordered laser scan into straight segments: clusters broken at range jumps and
// missing returns, then split-and-merge (iterative end-point fit) within each cluster, then a
// sample-consensus line fit (PCL RANSAC, refined by least squares on its inliers) of each
// segment short enough to be a target fin.

#include <Eigen/Core>
#include <vector>

#include "tracker/laser_scan.h"

namespace tether::tracker {

struct SegmenterParams {
  double jump_min = 0.10;          // m, consecutive points farther apart than this break a cluster,
  double jump_beams = 6.0;         // or farther than this many beam spacings at their range
  double split_threshold = 0.012;  // m, split where a point lies farther than this from the chord
  int min_points = 3;              // per segment
  double sac_threshold = 0.009;    // m, RANSAC inlier distance
  int sac_iterations = 40;
  double max_fit_length = 0.40;  // m, only segments up to this long get the RANSAC line fit
};

struct ScanSegment {
  std::vector<int> beams;           // beam indices of the line's inliers, in scan order
  Eigen::Vector2d centroid;         // sensor frame
  Eigen::Vector2d direction;        // unit, from the first towards the last beam
  double t_min = 0.0, t_max = 0.0;  // inlier extent along direction, from the centroid
  double rms = 0.0;                 // m, perpendicular residual RMS
  bool fitted = false;              // had the RANSAC line fit (short enough to be a fin)
  double length() const { return t_max - t_min; }
  Eigen::Vector2d endFirst() const { return centroid + t_min * direction; }
  Eigen::Vector2d endLast() const { return centroid + t_max * direction; }
};

class ScanSegmenter {
 public:
  explicit ScanSegmenter(const SegmenterParams& p = {}) : p_(p) {}
  const SegmenterParams& params() const { return p_; }

  // Clusters of consecutive valid beams (indices into scan) along `order`, a list of beam
  // indices in scan order (possibly wrapping around a full-circle scan).
  std::vector<std::vector<int>> clusters(const LaserScan& scan,
                                         const std::vector<int>& order) const;
  // Straight segments of every cluster.
  std::vector<ScanSegment> segments(const LaserScan& scan, const std::vector<int>& order) const;

 private:
  void split(const std::vector<Eigen::Vector2d>& pts, int lo, int hi,
             std::vector<std::pair<int, int>>* out) const;
  ScanSegment fitSegment(const LaserScan& scan, const std::vector<int>& beams,
                         const std::vector<Eigen::Vector2d>& pts) const;
  SegmenterParams p_;
};

// Least-squares line through points (centroid and unit direction, principal axis).
void fitLine(const std::vector<Eigen::Vector2d>& pts, Eigen::Vector2d* centroid,
             Eigen::Vector2d* direction);

}  // namespace tether::tracker
