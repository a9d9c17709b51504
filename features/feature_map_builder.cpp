#include "features/feature_map_builder.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <stdexcept>

#include "common/angle.h"
#include "features/triangulation.h"

namespace tether::features {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Reports progress from inside a parallel loop, about every 5 %.
class Ticker {
 public:
  Ticker(const BuildProgress& p, std::string stage, size_t total)
      : p_(p), stage_(std::move(stage)), total_(total) {}
  void tick() {
    const size_t d = ++done_;
    if (!p_ || (d % std::max<size_t>(1, total_ / 20) != 0 && d != total_)) return;
#pragma omp critical(feature_map_progress)
    p_(stage_, d, total_);
  }

 private:
  const BuildProgress& p_;
  std::string stage_;
  size_t total_;
  std::atomic<size_t> done_{0};
};

struct Pair {
  int i, j;
};

// Each image's nearest partners looking the same way, each pair once.
std::vector<Pair> capturePairs(const landmarks::TrainingSet& set, const BuildParams& p) {
  const int n = static_cast<int>(set.images.size());
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<double, int>> near;
    const auto& a = set.images[i].pose;
    for (int j = 0; j < n; ++j) {
      const auto& b = set.images[j].pose;
      const double d = std::hypot(a.x - b.x, a.y - b.y);
      if (j == i || d > p.pair_max_distance_m || d < 0.02) continue;  // no baseline: skip
      if (std::abs(common::angleDiff(a.theta, b.theta)) > p.pair_max_turn_rad) continue;
      near.push_back({d, j});
    }
    std::sort(near.begin(), near.end());
    if (static_cast<int>(near.size()) > p.pair_neighbours) near.resize(p.pair_neighbours);
    for (const auto& q : near) out.push_back({std::min(i, q.second), std::max(i, q.second)});
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::vector<Pair> pairs;
  for (const auto& q : out) pairs.push_back({q.first, q.second});
  return pairs;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

cv::Mat matchable(const cv::Mat& d, DetectorType t) {
  if (t == DetectorType::kOrb) return d;
  cv::Mat f;
  d.convertTo(f, CV_32F);
  return f;
}

// Ratio-test matches of image i's features in image j that lie within epipolar_px of the
// epipolar line the poses imply (the essential matrix of the known relative pose).
std::vector<std::pair<int, int>> matchPair(const ImageFeatures& fi, const ImageFeatures& fj,
                                           const cv::Mat& di, const cv::Mat& dj,
                                           const CameraPose& ci, const CameraPose& cj,
                                           const landmarks::CameraInfo& camera,
                                           const BuildParams& p) {
  std::vector<std::pair<int, int>> out;
  if (fi.keypoints.size() < 2 || fj.keypoints.size() < 2) return out;
  const Eigen::Matrix3d R = cj.R * ci.R.transpose();
  const Eigen::Vector3d t = cj.t - R * ci.t;
  const Eigen::Matrix3d E = skew(t) * R;
  cv::BFMatcher matcher(p.detector.type == DetectorType::kOrb ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(di, dj, knn, 2);
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > p.ratio * m[1].distance) continue;
    const cv::Point2f& a = fi.keypoints[m[0].queryIdx].pt;
    const cv::Point2f& b = fj.keypoints[m[0].trainIdx].pt;
    const Eigen::Vector3d xa = pixelRay({a.x, a.y}, camera), xb = pixelRay({b.x, b.y}, camera);
    const Eigen::Vector3d line = E * xa;
    const double d = std::abs(xb.dot(line)) / std::max(1e-12, line.head<2>().norm());
    if (d * camera.fx <= p.epipolar_px) out.push_back({m[0].queryIdx, m[0].trainIdx});
  }
  return out;
}

int findRoot(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// The descriptor nearest (L2 or Hamming) to all others of the track.
int medoid(const std::vector<std::pair<int, int>>& views, const std::vector<ImageFeatures>& feats,
           DetectorType type) {
  const size_t n = std::min<size_t>(views.size(), 30);
  const int norm = type == DetectorType::kOrb ? cv::NORM_HAMMING : cv::NORM_L2;
  int best = 0;
  double best_sum = 1e300;
  for (size_t a = 0; a < n; ++a) {
    double sum = 0.0;
    const cv::Mat da = feats[views[a].first].descriptors.row(views[a].second);
    for (size_t b = 0; b < n; ++b)
      if (a != b) sum += cv::norm(da, feats[views[b].first].descriptors.row(views[b].second), norm);
    if (sum < best_sum) best_sum = sum, best = static_cast<int>(a);
  }
  return best;
}

// Triangulates a track, dropping its worst view while it is beyond outlier_px.
bool solveTrack(std::vector<std::pair<int, int>> views, const std::vector<ImageFeatures>& feats,
                const std::vector<CameraPose>& cams, const landmarks::CameraInfo& camera,
                const BuildParams& p, Triangulated* tri, std::vector<std::pair<int, int>>* kept) {
  while (static_cast<int>(views.size()) >= p.min_views) {
    std::vector<Observation> obs;
    for (const auto& v : views) {
      const cv::Point2f& q = feats[v.first].keypoints[v.second].pt;
      obs.push_back({cams[v.first], {q.x, q.y}});
    }
    *tri = triangulate(obs, camera);
    if (tri->errors_px.size() != views.size()) return false;  // not solved (behind a camera)
    const auto worst = std::max_element(tri->errors_px.begin(), tri->errors_px.end());
    if (*worst <= p.outlier_px) {
      *kept = views;
      return tri->ok && tri->rms_px <= p.max_reprojection_px &&
             tri->max_angle_rad >= p.min_angle_rad;
    }
    views.erase(views.begin() + (worst - tri->errors_px.begin()));
  }
  return false;
}

}  // namespace

FeatureMap buildFeatureMap(const landmarks::TrainingSet& set, const landmarks::CameraInfo& camera,
                           const BuildParams& p, BuildStats* stats_out,
                           const BuildProgress& progress) {
  if (set.images.empty()) throw std::invalid_argument("buildFeatureMap: no training images");
  if (!camera.valid()) throw std::invalid_argument("buildFeatureMap: invalid camera intrinsics");
  const auto t_start = Clock::now();
  BuildStats st;
  const int n = static_cast<int>(set.images.size());
  st.images = n;
  std::vector<ImageFeatures> feats(n);
  std::vector<cv::Mat> desc(n);
  std::vector<CameraPose> cams(n);
  {
    Ticker tick(progress, "detecting", n);
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < n; ++i) {
      feats[i] = detectFeatures(set.images[i].image, p.detector);
      desc[i] = matchable(feats[i].descriptors, p.detector.type);
      cams[i] = cameraPose(set.images[i].pose, p.mount);
      tick.tick();
    }
  }
  std::vector<int> offset(n + 1, 0);
  for (int i = 0; i < n; ++i)
    offset[i + 1] = offset[i] + static_cast<int>(feats[i].keypoints.size());
  st.keypoints = offset[n];
  st.seconds_detect = since(t_start);

  const auto t_match = Clock::now();
  const std::vector<Pair> pairs = capturePairs(set, p);
  st.pairs = static_cast<int>(pairs.size());
  std::vector<std::vector<std::pair<int, int>>> matches(pairs.size());
  {
    Ticker tick(progress, "matching", pairs.size());
#pragma omp parallel for schedule(dynamic)
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
      const Pair& q = pairs[k];
      matches[k] =
          matchPair(feats[q.i], feats[q.j], desc[q.i], desc[q.j], cams[q.i], cams[q.j], camera, p);
      tick.tick();
    }
  }
  std::vector<int> parent(offset[n]);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    st.matches += static_cast<long>(matches[k].size());
    for (const auto& m : matches[k]) {
      const int a = findRoot(parent, offset[pairs[k].i] + m.first);
      const int b = findRoot(parent, offset[pairs[k].j] + m.second);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  st.seconds_match = since(t_match);

  const auto t_tri = Clock::now();
  std::map<int, std::vector<std::pair<int, int>>> groups;  // root -> (image, keypoint)
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < offset[i + 1] - offset[i]; ++k)
      groups[findRoot(parent, offset[i] + k)].push_back({i, k});
  std::vector<std::vector<std::pair<int, int>>> tracks;
  for (auto& g : groups) {
    if (static_cast<int>(g.second.size()) < p.min_views) continue;
    // Two features of one image in one track: an ambiguous chain (repeated texture); dropped.
    bool twice = false;
    for (size_t a = 1; a < g.second.size() && !twice; ++a)
      twice = g.second[a].first == g.second[a - 1].first;
    if (!twice) tracks.push_back(std::move(g.second));
  }
  st.tracks = static_cast<long>(tracks.size());
  std::vector<char> keep(tracks.size(), 0);
  std::vector<MapPoint> points(tracks.size());
  std::vector<int> chosen(tracks.size(), -1);
  std::vector<std::vector<std::pair<int, int>>> kept_views(tracks.size());
  {
    Ticker tick(progress, "triangulating", tracks.size());
#pragma omp parallel for schedule(dynamic, 64)
    for (int t = 0; t < static_cast<int>(tracks.size()); ++t) {
      Triangulated tri;
      if (solveTrack(tracks[t], feats, cams, camera, p, &tri, &kept_views[t])) {
        keep[t] = 1;
        MapPoint& mp = points[t];
        mp.position = tri.position;
        mp.views = static_cast<int>(kept_views[t].size());
        mp.reprojection_px = tri.rms_px;
        double s = 0.0, c = 0.0;
        for (const auto& v : kept_views[t]) {
          s += std::sin(set.images[v.first].pose.theta);
          c += std::cos(set.images[v.first].pose.theta);
        }
        mp.view_heading = std::atan2(s, c);
        chosen[t] = medoid(kept_views[t], feats, p.detector.type);
      }
      tick.tick();
    }
  }
  FeatureMap map;
  map.camera = camera;
  map.mount = p.mount;
  map.detector = p.detector;
  map.training_images = n;
  const int bytes = descriptorBytes(p.detector.type);
  const int kept = static_cast<int>(std::count(keep.begin(), keep.end(), 1));
  map.descriptors.create(kept, bytes, CV_8U);
  int row = 0;
  for (size_t t = 0; t < tracks.size(); ++t) {
    if (!keep[t]) continue;
    const auto& v = kept_views[t][chosen[t]];
    feats[v.first].descriptors.row(v.second).copyTo(map.descriptors.row(row++));
    map.points.push_back(points[t]);
  }
  st.points = kept;
  st.seconds_triangulate = since(t_tri);
  map.build_seconds = since(t_start);
  if (stats_out) *stats_out = st;
  return map;
}

}  // namespace tether::features
