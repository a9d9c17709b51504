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
#include "features/capture_attitude.h"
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
std::vector<Pair> capturePairs(const learning::TrainingSet& set, const BuildParams& p) {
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

// Pixel distance of b (in image j) from the epipolar line of a (in image i) the poses imply
// (the essential matrix of the known relative pose).
double epipolarPx(const cv::Point2f& a, const cv::Point2f& b, const CameraPose& ci,
                  const CameraPose& cj, const landmarks::CameraInfo& camera) {
  const Eigen::Matrix3d R = cj.R * ci.R.transpose();
  const Eigen::Matrix3d E = skew(cj.t - R * ci.t) * R;
  const Eigen::Vector3d xa = pixelRay({a.x, a.y}, camera), xb = pixelRay({b.x, b.y}, camera);
  const Eigen::Vector3d line = E * xa;
  return camera.fx * std::abs(xb.dot(line)) / std::max(1e-12, line.head<2>().norm());
}

// Ratio-test matches of image i's features in image j within max_px of their epipolar lines.
std::vector<std::pair<int, int>> matchPair(const ImageFeatures& fi, const ImageFeatures& fj,
                                           const cv::Mat& di, const cv::Mat& dj,
                                           const CameraPose& ci, const CameraPose& cj,
                                           const landmarks::CameraInfo& camera,
                                           const BuildParams& p, double max_px) {
  std::vector<std::pair<int, int>> out;
  if (fi.keypoints.size() < 2 || fj.keypoints.size() < 2) return out;
  cv::BFMatcher matcher(p.detector.type == DetectorType::kOrb ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(di, dj, knn, 2);
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance > p.ratio * m[1].distance) continue;
    if (epipolarPx(fi.keypoints[m[0].queryIdx].pt, fj.keypoints[m[0].trainIdx].pt, ci, cj,
                   camera) <= max_px)
      out.push_back({m[0].queryIdx, m[0].trainIdx});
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

struct Tests {
  double epipolar_px, outlier_px, max_rms_px;
};

// Triangulates a track, dropping its worst view while it is beyond outlier_px.
bool solveTrack(std::vector<std::pair<int, int>> views, const std::vector<ImageFeatures>& feats,
                const std::vector<CameraPose>& cams, const landmarks::CameraInfo& camera,
                const BuildParams& p, const Tests& tests, Triangulated* tri,
                std::vector<std::pair<int, int>>* kept) {
  while (static_cast<int>(views.size()) >= p.min_views) {
    std::vector<Observation> obs;
    for (const auto& v : views) {
      const cv::Point2f& q = feats[v.first].keypoints[v.second].pt;
      obs.push_back({cams[v.first], {q.x, q.y}});
    }
    *tri = triangulate(obs, camera);
    if (tri->errors_px.size() != views.size()) return false;  // not solved (behind a camera)
    const auto worst = std::max_element(tri->errors_px.begin(), tri->errors_px.end());
    if (*worst <= tests.outlier_px) {
      *kept = views;
      return tri->ok && tri->rms_px <= tests.max_rms_px && tri->max_angle_rad >= p.min_angle_rad;
    }
    views.erase(views.begin() + (worst - tri->errors_px.begin()));
  }
  return false;
}

// Everything one round needs from the images, fixed over the rounds.
struct Detected {
  std::vector<ImageFeatures> feats;
  std::vector<int> offset;  // first global keypoint index of each image
  std::vector<Pair> pairs;
  std::vector<std::vector<std::pair<int, int>>> matches;  // per pair, at the loosest test
};

// Matches within the round's epipolar test chained by union-find into tracks of min_views
// images or more; a chain holding two features of one image (a repeated texture) is dropped.
std::vector<std::vector<std::pair<int, int>>> formTracks(const Detected& d,
                                                         const std::vector<CameraPose>& cams,
                                                         const landmarks::CameraInfo& camera,
                                                         const BuildParams& p, double epipolar_px,
                                                         long* matches_kept) {
  const int n = static_cast<int>(d.feats.size());
  std::vector<int> parent(d.offset[n]);
  std::iota(parent.begin(), parent.end(), 0);
  *matches_kept = 0;
  for (size_t k = 0; k < d.pairs.size(); ++k) {
    const int i = d.pairs[k].i, j = d.pairs[k].j;
    for (const auto& m : d.matches[k]) {
      if (epipolarPx(d.feats[i].keypoints[m.first].pt, d.feats[j].keypoints[m.second].pt, cams[i],
                     cams[j], camera) > epipolar_px)
        continue;
      ++*matches_kept;
      const int a = findRoot(parent, d.offset[i] + m.first);
      const int b = findRoot(parent, d.offset[j] + m.second);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::map<int, std::vector<std::pair<int, int>>> groups;  // root -> (image, keypoint)
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < d.offset[i + 1] - d.offset[i]; ++k)
      groups[findRoot(parent, d.offset[i] + k)].push_back({i, k});
  std::vector<std::vector<std::pair<int, int>>> tracks;
  for (auto& g : groups) {
    if (static_cast<int>(g.second.size()) < p.min_views) continue;
    bool twice = false;
    for (size_t a = 1; a < g.second.size() && !twice; ++a)
      twice = g.second[a].first == g.second[a - 1].first;
    if (!twice) tracks.push_back(std::move(g.second));
  }
  return tracks;
}

struct Solved {
  std::vector<char> keep;
  std::vector<Triangulated> tri;
  std::vector<std::vector<std::pair<int, int>>> views;  // kept
};

Solved solveTracks(const std::vector<std::vector<std::pair<int, int>>>& tracks, const Detected& d,
                   const std::vector<CameraPose>& cams, const landmarks::CameraInfo& camera,
                   const BuildParams& p, const Tests& tests, Ticker* tick) {
  Solved s;
  s.keep.assign(tracks.size(), 0);
  s.tri.resize(tracks.size());
  s.views.resize(tracks.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (int t = 0; t < static_cast<int>(tracks.size()); ++t) {
    s.keep[t] = solveTrack(tracks[t], d.feats, cams, camera, p, tests, &s.tri[t], &s.views[t]);
    if (tick) tick->tick();
  }
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Each capture's attitude refined against the solved points it sees; *rms_before/after: the
// captures' median rms pixel error.
void refineCameras(const Solved& s, const Detected& d, const landmarks::CameraInfo& camera,
                   std::vector<CameraPose>* cams, std::vector<Eigen::Vector3d>* total_rotation,
                   double* rms_before, double* rms_after) {
  const int n = static_cast<int>(cams->size());
  std::vector<std::vector<PointSighting>> seen(n);
  for (size_t t = 0; t < s.keep.size(); ++t) {
    if (!s.keep[t]) continue;
    for (const auto& v : s.views[t]) {
      const cv::Point2f& q = d.feats[v.first].keypoints[v.second].pt;
      seen[v.first].push_back({s.tri[t].position, {q.x, q.y}});
    }
  }
  std::vector<double> before(n, -1.0), after(n, -1.0);
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < n; ++i) {
    const AttitudeRefinement r = refineCaptureAttitude((*cams)[i], seen[i], camera);
    (*cams)[i] = r.camera;
    (*total_rotation)[i] += r.rotation;
    if (r.sightings > 0) before[i] = r.rms_before_px, after[i] = r.rms_after_px;
  }
  std::vector<double> b, a;
  for (int i = 0; i < n; ++i)
    if (before[i] >= 0) b.push_back(before[i]), a.push_back(after[i]);
  *rms_before = median(b);
  *rms_after = median(a);
}

// The loosest tests in the first round, narrowing geometrically to the final ones.
Tests roundTests(const BuildParams& p, int round) {
  const Tests last{p.epipolar_px, p.outlier_px, p.max_reprojection_px};
  if (p.attitude_passes <= 0 || round >= p.attitude_passes) return last;
  const double f = static_cast<double>(p.attitude_passes - round) / p.attitude_passes;
  auto widen = [&](double final_px) {
    return final_px * std::pow(std::max(1.0, p.loose_px / final_px), f);
  };
  return {widen(p.epipolar_px), widen(p.outlier_px), widen(p.max_reprojection_px)};
}

Detected detectAndMatch(const learning::TrainingSet& set, const std::vector<CameraPose>& cams,
                        const landmarks::CameraInfo& camera, const BuildParams& p,
                        const BuildProgress& progress, BuildStats* st) {
  const auto t0 = Clock::now();
  const int n = static_cast<int>(set.images.size());
  Detected d;
  d.feats.resize(n);
  std::vector<cv::Mat> desc(n);
  {
    Ticker tick(progress, "detecting", n);
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < n; ++i) {
      d.feats[i] = detectFeatures(set.images[i].image, p.detector);
      desc[i] = matchable(d.feats[i].descriptors, p.detector.type);
      tick.tick();
    }
  }
  d.offset.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    d.offset[i + 1] = d.offset[i] + static_cast<int>(d.feats[i].keypoints.size());
  st->keypoints = d.offset[n];
  st->seconds_detect = since(t0);
  const auto t_match = Clock::now();
  d.pairs = capturePairs(set, p);
  st->pairs = static_cast<int>(d.pairs.size());
  d.matches.resize(d.pairs.size());
  const double loosest = roundTests(p, 0).epipolar_px;
  Ticker tick(progress, "matching", d.pairs.size());
#pragma omp parallel for schedule(dynamic)
  for (int k = 0; k < static_cast<int>(d.pairs.size()); ++k) {
    const Pair& q = d.pairs[k];
    d.matches[k] = matchPair(d.feats[q.i], d.feats[q.j], desc[q.i], desc[q.j], cams[q.i], cams[q.j],
                             camera, p, loosest);
    tick.tick();
  }
  st->seconds_match = since(t_match);
  return d;
}

FeatureMap assembleMap(const learning::TrainingSet& set, const Detected& d, const Solved& s,
                       const landmarks::CameraInfo& camera, const BuildParams& p) {
  FeatureMap map;
  map.camera = camera;
  map.mount = p.mount;
  map.detector = p.detector;
  map.training_images = static_cast<int>(set.images.size());
  const int kept = static_cast<int>(std::count(s.keep.begin(), s.keep.end(), 1));
  map.descriptors.create(kept, descriptorBytes(p.detector.type), CV_8U);
  std::vector<int> chosen(s.keep.size(), -1);
#pragma omp parallel for schedule(dynamic, 64)
  for (int t = 0; t < static_cast<int>(s.keep.size()); ++t)
    if (s.keep[t]) chosen[t] = medoid(s.views[t], d.feats, p.detector.type);
  int row = 0;
  for (size_t t = 0; t < s.keep.size(); ++t) {
    if (!s.keep[t]) continue;
    MapPoint mp;
    mp.position = s.tri[t].position;
    mp.views = static_cast<int>(s.views[t].size());
    mp.reprojection_px = s.tri[t].rms_px;
    double sn = 0.0, cs = 0.0;
    for (const auto& v : s.views[t]) {
      sn += std::sin(set.images[v.first].pose.theta);
      cs += std::cos(set.images[v.first].pose.theta);
    }
    mp.view_heading = std::atan2(sn, cs);
    const auto& v = s.views[t][chosen[t]];
    d.feats[v.first].descriptors.row(v.second).copyTo(map.descriptors.row(row++));
    map.points.push_back(mp);
  }
  return map;
}

}  // namespace

FeatureMap buildFeatureMap(const learning::TrainingSet& set, const landmarks::CameraInfo& camera,
                           const BuildParams& p, BuildStats* stats_out,
                           const BuildProgress& progress) {
  std::vector<CameraPose> cams;
  for (const auto& im : set.images) cams.push_back(cameraPose(im.pose, p.mount));
  return buildFeatureMapFrom(set, std::move(cams), camera, p, stats_out, progress);
}

FeatureMap buildFeatureMapFrom(const learning::TrainingSet& set, std::vector<CameraPose> cams,
                               const landmarks::CameraInfo& camera, const BuildParams& p,
                               BuildStats* stats_out, const BuildProgress& progress) {
  if (set.images.empty()) throw std::invalid_argument("buildFeatureMap: no training images");
  if (!camera.valid()) throw std::invalid_argument("buildFeatureMap: invalid camera intrinsics");
  if (cams.size() != set.images.size())
    throw std::invalid_argument("buildFeatureMapFrom: " + std::to_string(cams.size()) +
                                " camera poses for " + std::to_string(set.images.size()) +
                                " images");
  const auto t_start = Clock::now();
  BuildStats st;
  st.images = static_cast<int>(set.images.size());
  const Detected d = detectAndMatch(set, cams, camera, p, progress, &st);
  const auto t_tri = Clock::now();
  std::vector<Eigen::Vector3d> rotation(cams.size(), Eigen::Vector3d::Zero());
  const int rounds = std::max(0, p.attitude_passes);
  Solved s;
  for (int round = 0; round <= rounds; ++round) {
    const Tests tests = roundTests(p, round);
    const auto tracks = formTracks(d, cams, camera, p, tests.epipolar_px, &st.matches);
    st.tracks = static_cast<long>(tracks.size());
    Ticker tick(progress, "triangulating", tracks.size());
    s = solveTracks(tracks, d, cams, camera, p, tests, round == rounds ? &tick : nullptr);
    if (round == rounds) break;
    double before = 0.0, after = 0.0;
    refineCameras(s, d, camera, &cams, &rotation, &before, &after);
    if (round == 0) st.capture_rms_before_px = before;
    st.capture_rms_after_px = after;
  }
  double sum = 0.0;
  for (const auto& r : rotation)
    if (r.squaredNorm() > 0) sum += r.squaredNorm(), ++st.captures_refined;
  if (st.captures_refined > 0)
    st.attitude_correction_deg = std::sqrt(sum / st.captures_refined) * 180.0 / M_PI;
  FeatureMap map = assembleMap(set, d, s, camera, p);
  st.points = static_cast<int>(map.points.size());
  st.seconds_triangulate = since(t_tri);
  map.build_seconds = since(t_start);
  if (stats_out) *stats_out = st;
  return map;
}

}  // namespace tether::features
