#include "landmarks/landmark_tracker.h"

#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

#include "common/angle.h"
#include "landmarks/correlation_peak.h"
#include "landmarks/landmark_predictor.h"

namespace tether::landmarks {

void TrackingParams::validate() const {
  auto bad = [](const char* field, double v, const char* want) {
    throw std::invalid_argument(std::string("tracking parameter ") + field + " = " +
                                std::to_string(v) + ": expected " + want);
  };
  if (patch_half < 2 || patch_half > 40) bad("patch_half", patch_half, "2..40");
  if (search_radius < 1 || search_radius > 100) bad("search_radius", search_radius, "1..100");
  if (wide_search_radius < search_radius || wide_search_radius > 200)
    bad("wide_search_radius", wide_search_radius, "search_radius..200");
  if (!(min_correlation > -1.0 && min_correlation < 1.0))
    bad("min_correlation", min_correlation, "-1 < value < 1");
  if (neighbours < 1) bad("neighbours", neighbours, ">= 1");
  if (!(neighbour_radius >= 1.0)) bad("neighbour_radius", neighbour_radius, ">= 1");
  if (max_prototypes < 1) bad("max_prototypes", max_prototypes, ">= 1");
}

std::vector<std::vector<int>> poseNeighbours(const std::vector<Eigen::Vector2d>& poses,
                                             const TrackingParams& p) {
  const int n = static_cast<int>(poses.size());
  std::vector<double> nn;
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      const double d = (poses[i] - poses[j]).norm();
      if (j != i && d > 1e-9) best = std::min(best, d);
    }
    if (std::isfinite(best)) nn.push_back(best);
  }
  double spacing = 0.0;
  if (!nn.empty()) {
    std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
    spacing = nn[nn.size() / 2];
  }
  // Small slack so that a regular grid's diagonal neighbours stay in for radius factors >= 1.5.
  const double radius = p.neighbour_radius * spacing * (1.0 + 1e-6);
  std::vector<std::vector<int>> out(n);
  std::vector<std::pair<double, int>> cand;
  for (int i = 0; i < n; ++i) {
    cand.clear();
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double d = (poses[i] - poses[j]).norm();
      if (d <= radius) cand.push_back({d, j});
    }
    std::sort(cand.begin(), cand.end());
    for (const auto& c : cand) out[i].push_back(c.second);
  }
  return out;
}

int bootstrapIndex(const std::vector<Eigen::Vector2d>& poses) {
  if (poses.empty()) throw std::invalid_argument("bootstrapIndex: no poses");
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& q : poses) c += q;
  c /= static_cast<double>(poses.size());
  int best = 0;
  for (size_t i = 1; i < poses.size(); ++i)
    if ((poses[i] - c).squaredNorm() < (poses[best] - c).squaredNorm()) best = static_cast<int>(i);
  return best;
}

cv::Mat extractPatch(const cv::Mat& gray, const Eigen::Vector2d& uv, int half) {
  cv::Mat patch;
  cv::getRectSubPix(gray, cv::Size(2 * half + 1, 2 * half + 1),
                    cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y())), patch);
  return patch;
}

bool epipolarSegment(const Eigen::Vector2d& uv, const Eigen::Vector2d& xy_from, double theta_from,
                     const Eigen::Vector2d& xy_to, double theta_to, const CameraInfo& camera,
                     double min_depth_m, Eigen::Vector2d* far, Eigen::Vector2d* near) {
  const double a = (uv.x() - camera.cx) / camera.fx, b = (uv.y() - camera.cy) / camera.fy;
  const Eigen::Vector2d d = xy_to - xy_from;
  const double c = std::cos(theta_from), s = std::sin(theta_from);
  const double forward = d.x() * c + d.y() * s;  // along the first camera's optical axis
  const double right = d.x() * s - d.y() * c;    // to its right (u grows to the right)
  const double turn = common::angleDiff(theta_to, theta_from);
  const double ct = std::cos(turn), st = std::sin(turn);
  // The ray point at inverse depth w, seen by the second camera.
  auto at = [&](double w, Eigen::Vector2d* out) {
    const double den = 1.0 - forward * w;
    if (!(den > 1e-3)) return false;
    double a2, b2;
    if (!turnNormalised((a - right * w) / den, b / den, ct, st, &a2, &b2)) return false;
    *out = {camera.cx + camera.fx * a2, camera.cy + camera.fy * b2};
    return true;
  };
  if (!at(0.0, far)) return false;
  double w_max = 1.0 / min_depth_m;
  if (forward > 0.0) w_max = std::min(w_max, 0.9 / forward);  // not past the point
  if (!at(w_max, near)) *near = *far;
  return true;
}

namespace {

// Distance from p to the segment a-b.
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// (u, v) at `target` from matched neighbours: a weighted local linear model uv = m + G (x - c)
// about the neighbours' weighted centroid c, with G by least squares, minimum-norm where the
// neighbours do not span both directions (no extrapolation along an unseen direction), then
// evaluated at the target. *determined tells whether G had full rank.
Eigen::Vector2d predictUv(const std::vector<Eigen::Vector2d>& poses,
                          const std::vector<TrackObservation*>& matched, int target,
                          bool* determined) {
  *determined = false;
  if (matched.size() == 1) return matched[0]->uv;
  const int m = static_cast<int>(matched.size());
  double scale = 0.0;
  for (const auto* o : matched) scale = std::max(scale, (poses[o->image] - poses[target]).norm());
  if (!(scale > 0.0)) scale = 1.0;
  std::vector<double> w(m);
  double wsum = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), mean = Eigen::Vector2d::Zero();
  for (int r = 0; r < m; ++r) {
    const double d = (poses[matched[r]->image] - poses[target]).norm() / scale;
    w[r] = 1.0 / std::max(d, 1e-3);
    wsum += w[r];
    c += w[r] * poses[matched[r]->image];
    mean += w[r] * matched[r]->uv;
  }
  c /= wsum;
  mean /= wsum;
  Eigen::MatrixXd A(m, 2), B(m, 2);
  for (int r = 0; r < m; ++r) {
    const double sw = std::sqrt(w[r]);
    A.row(r) = sw * ((poses[matched[r]->image] - c) / scale).transpose();
    B.row(r) = sw * (matched[r]->uv - mean).transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(0.1);
  *determined = svd.rank() == 2;
  const Eigen::Matrix2d G = svd.solve(B);  // rows: d/dx, d/dy (scaled)
  return mean + G.transpose() * ((poses[target] - c) / scale);
}

}  // namespace

Track trackFeature(const std::vector<cv::Mat>& images, const std::vector<Eigen::Vector2d>& poses,
                   const std::vector<std::vector<int>>& neighbours, int bootstrap,
                   const Eigen::Vector2d& start_uv, const TrackingParams& p,
                   const TrackingGeometry* geometry) {
  const int n = static_cast<int>(images.size());
  if (static_cast<int>(poses.size()) != n || static_cast<int>(neighbours.size()) != n) {
    throw std::invalid_argument("trackFeature: images, poses and neighbours differ in number");
  }
  if (geometry && (static_cast<int>(geometry->headings.size()) != n ||
                   !geometry->camera.valid() || !(geometry->min_depth_m > 0.0) ||
                   !(geometry->band_px >= 0.0))) {
    throw std::invalid_argument("trackFeature: geometry needs one heading per image, a valid "
                                "camera, min_depth_m > 0 and band_px >= 0");
  }
  if (bootstrap < 0 || bootstrap >= n) throw std::invalid_argument("trackFeature: bad bootstrap");
  const int h = p.patch_half, side = 2 * h + 1;
  const cv::Size size = images[bootstrap].size();

  enum State : char { kUnseen, kMatched, kFailed };
  std::vector<State> state(n, kUnseen);
  std::vector<TrackObservation> obs(n);
  Track track;
  track.bootstrap = bootstrap;
  obs[bootstrap] = {bootstrap, start_uv, 1.0};
  state[bootstrap] = kMatched;
  track.observations.push_back(obs[bootstrap]);

  // Frontier ordered by pose distance to the neighbour that proposed it (ties: nearer the
  // bootstrap first), so the track grows through its nearest neighbours.
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> frontier;
  const size_t k_grow = static_cast<size_t>(p.neighbours);
  auto propose = [&](int from) {
    for (size_t m = 0; m < std::min(k_grow, neighbours[from].size()); ++m) {
      const int j = neighbours[from][m];
      if (state[j] != kUnseen) continue;
      const double key = (poses[j] - poses[from]).norm() + 1e-3 * (poses[j] - poses[bootstrap]).norm();
      frontier.push({key, j});
    }
  };
  propose(bootstrap);

  std::vector<TrackObservation*> matched;
  cv::Mat score;
  while (!frontier.empty()) {
    const int j = frontier.top().second;
    frontier.pop();
    if (state[j] != kUnseen) continue;
    matched.clear();
    for (int k : neighbours[j])
      if (state[k] == kMatched) matched.push_back(&obs[k]);
    if (matched.empty()) continue;  // cannot happen: it was proposed by a match
    bool determined = false;
    const Eigen::Vector2d pred = predictUv(poses, matched, j, &determined);
    const int radius = determined ? p.search_radius : p.wide_search_radius;
    // The template: the patch at the nearest matched neighbour's match.
    const TrackObservation* nearest = matched[0];
    for (const auto* o : matched)
      if ((poses[o->image] - poses[j]).squaredNorm() <
          (poses[nearest->image] - poses[j]).squaredNorm())
        nearest = o;
    state[j] = kFailed;
    if (images[j].size() != size) continue;
    // The searched region: a window around the prediction, or the band around the epipolar
    // segment from the template's image while the local fit is underdetermined.
    Eigen::Vector2d seg_a, seg_b;
    const bool epipolar =
        !determined && geometry &&
        epipolarSegment(nearest->uv, poses[nearest->image], geometry->headings[nearest->image],
                        poses[j], geometry->headings[j], geometry->camera, geometry->min_depth_m,
                        &seg_a, &seg_b);
    if (!epipolar && (pred.x() < h || pred.y() < h || pred.x() > size.width - 1 - h ||
                      pred.y() > size.height - 1 - h)) {
      continue;  // the landmark leaves the field of view
    }
    const cv::Mat templ = extractPatch(images[nearest->image], nearest->uv, h);
    int x0, y0, x1, y1;
    if (epipolar) {
      const double m = geometry->band_px + h + 1;
      x0 = static_cast<int>(std::floor(std::min(seg_a.x(), seg_b.x()) - m));
      y0 = static_cast<int>(std::floor(std::min(seg_a.y(), seg_b.y()) - m));
      x1 = static_cast<int>(std::ceil(std::max(seg_a.x(), seg_b.x()) + m)) + 1;
      y1 = static_cast<int>(std::ceil(std::max(seg_a.y(), seg_b.y()) + m)) + 1;
    } else {
      x0 = static_cast<int>(std::lround(pred.x())) - h - radius;
      y0 = static_cast<int>(std::lround(pred.y())) - h - radius;
      x1 = static_cast<int>(std::lround(pred.x())) + h + radius + 1;
      y1 = static_cast<int>(std::lround(pred.y())) + h + radius + 1;
    }
    x0 = std::max(0, x0);
    y0 = std::max(0, y0);
    x1 = std::min(size.width, x1);
    y1 = std::min(size.height, y1);
    if (x1 - x0 < side || y1 - y0 < side) continue;
    cv::matchTemplate(images[j](cv::Rect(x0, y0, x1 - x0, y1 - y0)), templ, score,
                      cv::TM_CCOEFF_NORMED);
    double best = -2.0;
    cv::Point at;
    if (epipolar) {
      for (int r = 0; r < score.rows; ++r)
        for (int c = 0; c < score.cols; ++c) {
          const float sc = score.at<float>(r, c);
          if (sc <= best) continue;
          if (segmentDistance(Eigen::Vector2d(x0 + c + h, y0 + r + h), seg_a, seg_b) >
              geometry->band_px)
            continue;
          best = sc;
          at = {c, r};
        }
    } else {
      cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
    }
    if (!(best >= p.min_correlation)) continue;
    const Eigen::Vector2d peak = subPixelPeak(score, at);
    obs[j] = {j, {x0 + peak.x() + h, y0 + peak.y() + h}, best};
    state[j] = kMatched;
    track.observations.push_back(obs[j]);
    propose(j);
  }
  return track;
}

}  // namespace tether::landmarks
