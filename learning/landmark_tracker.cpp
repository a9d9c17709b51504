#include "learning/landmark_tracker.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <queue>
#include <stdexcept>
#include <string>

#include "common/angle.h"
#include "landmarks/correlation_peak.h"
#include "landmarks/landmark_predictor.h"

namespace tether::learning {

std::vector<std::vector<int>> poseNeighbours(const std::vector<Eigen::Vector2d>& poses,
                                             const landmarks::TrackingParams& p) {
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

namespace {

// The ray through `uv` of the camera at (xy_from, theta_from), seen from (xy_to, theta_to), by
// inverse depth w (1/m, along the first camera's axis): where it appears, and how many times
// larger than in the first image a feature at that depth appears (the ratio of its depths).
class EpipolarRay {
 public:
  EpipolarRay(const Eigen::Vector2d& uv, const Eigen::Vector2d& xy_from, double theta_from,
              const Eigen::Vector2d& xy_to, double theta_to, const landmarks::CameraInfo& camera)
      : camera_(camera) {
    a_ = (uv.x() - camera.cx) / camera.fx;
    b_ = (uv.y() - camera.cy) / camera.fy;
    const Eigen::Vector2d d = xy_to - xy_from;
    const double c = std::cos(theta_from), s = std::sin(theta_from);
    forward_ = d.x() * c + d.y() * s;  // along the first camera's optical axis
    right_ = d.x() * s - d.y() * c;    // to its right (u grows to the right)
    const double turn = common::angleDiff(theta_to, theta_from);
    ct_ = std::cos(turn);
    st_ = std::sin(turn);
  }
  bool at(double w, Eigen::Vector2d* out) const {
    const double den = 1.0 - forward_ * w;
    if (!(den > 1e-3)) return false;
    double a2, b2;
    if (!landmarks::turnNormalised((a_ - right_ * w) / den, b_ / den, ct_, st_, &a2, &b2))
      return false;
    *out = {camera_.cx + camera_.fx * a2, camera_.cy + camera_.fy * b2};
    return true;
  }
  // depth_from / depth_to = 1 / (alpha - beta w): the second camera's depth, in units of the
  // first's, is linear in w (the pinhole turn divides by cos - a' sin).
  double alpha() const { return ct_ - a_ * st_; }
  double beta() const { return forward_ * ct_ - right_ * st_; }
  double scale(double w) const {
    const double den = alpha() - beta() * w;
    return den > 1e-9 ? 1.0 / den : std::numeric_limits<double>::infinity();
  }
  double maxInverseDepth(double min_depth_m) const {
    double w_max = 1.0 / min_depth_m;
    if (forward_ > 0.0) w_max = std::min(w_max, 0.9 / forward_);  // not past the point
    return w_max;
  }

 private:
  const landmarks::CameraInfo& camera_;
  double a_ = 0.0, b_ = 0.0, forward_ = 0.0, right_ = 0.0, ct_ = 1.0, st_ = 0.0;
};

}  // namespace

bool epipolarSegment(const Eigen::Vector2d& uv, const Eigen::Vector2d& xy_from, double theta_from,
                     const Eigen::Vector2d& xy_to, double theta_to,
                     const landmarks::CameraInfo& camera, double min_depth_m, Eigen::Vector2d* far,
                     Eigen::Vector2d* near) {
  const EpipolarRay ray(uv, xy_from, theta_from, xy_to, theta_to, camera);
  if (!ray.at(0.0, far)) return false;
  if (!ray.at(ray.maxInverseDepth(min_depth_m), near)) *near = *far;
  return true;
}

cv::Mat scaledPatch(const cv::Mat& gray, const Eigen::Vector2d& uv, int half, double scale) {
  if (!(scale > 0.0)) throw std::invalid_argument("scaledPatch: scale must be > 0");
  if (std::abs(std::log(scale)) < 1e-3) return extractPatch(gray, uv, half);
  // Template pixel (x, y) samples the image at uv + ((x, y) - half) / scale.
  const double k = 1.0 / scale;
  const cv::Mat M =
      (cv::Mat_<double>(2, 3) << k, 0.0, uv.x() - half * k, 0.0, k, uv.y() - half * k);
  cv::Mat patch;
  cv::warpAffine(gray, patch, M, cv::Size(2 * half + 1, 2 * half + 1),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return patch;
}

namespace {

// Template scales: at most this far from 1 (a 17 px template from a 6 px patch carries nothing),
// and at most this factor apart over one piece of an epipolar segment.
constexpr double kMaxScale = 3.0;
constexpr double kScaleStep = 1.1;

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

// The track's point in 3-D (x, y in the world, z up from the cameras' common height) as the
// least-squares intersection of the rays of its matches: sum (I - d d^T) (P - o) = 0.
class RayIntersection {
 public:
  void add(const Eigen::Vector2d& uv, const Eigen::Vector2d& xy, double theta,
           const landmarks::CameraInfo& camera) {
    const double a = (uv.x() - camera.cx) / camera.fx, b = (uv.y() - camera.cy) / camera.fy;
    const double c = std::cos(theta), s = std::sin(theta);
    const Eigen::Vector3d d = Eigen::Vector3d(c + a * s, s - a * c, -b).normalized();
    const Eigen::Matrix3d Q = Eigen::Matrix3d::Identity() - d * d.transpose();
    N_ += Q;
    r_ += Q * Eigen::Vector3d(xy.x(), xy.y(), 0.0);
    ++rays_;
  }
  // False while the rays are (nearly) parallel: too little baseline to place the point.
  bool point(Eigen::Vector3d* P) const {
    if (rays_ < 2) return false;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(N_);
    const Eigen::Vector3d ev = es.eigenvalues();  // ascending
    if (!(ev(0) > 1e-4 * ev(2))) return false;    // rays within ~1 degree of each other
    *P = es.eigenvectors() * ((es.eigenvectors().transpose() * r_).cwiseQuotient(ev));
    return true;
  }

 private:
  Eigen::Matrix3d N_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r_ = Eigen::Vector3d::Zero();
  int rays_ = 0;
};

// Depth of a 3-D point along the optical axis of the camera at (xy, theta).
double depthAlongAxis(const Eigen::Vector3d& P, const Eigen::Vector2d& xy, double theta) {
  return (P.head<2>() - xy).dot(Eigen::Vector2d(std::cos(theta), std::sin(theta)));
}

// The best normalized correlation of `templ` in `region` of `image` (top-left x0, y0) at
// positions `accept` allows; false when the region cannot hold the template or nothing passes.
template <typename Accept>
bool bestMatch(const cv::Mat& image, int x0, int y0, int x1, int y1, const cv::Mat& templ,
               Accept accept, double* best, Eigen::Vector2d* uv) {
  const int side = templ.cols, h = side / 2;
  x0 = std::max(0, x0);
  y0 = std::max(0, y0);
  x1 = std::min(image.cols, x1);
  y1 = std::min(image.rows, y1);
  if (x1 - x0 < side || y1 - y0 < side) return false;
  cv::Mat score;
  cv::matchTemplate(image(cv::Rect(x0, y0, x1 - x0, y1 - y0)), templ, score, cv::TM_CCOEFF_NORMED);
  double top = -2.0;
  cv::Point at;
  for (int r = 0; r < score.rows; ++r)
    for (int c = 0; c < score.cols; ++c) {
      const float sc = score.at<float>(r, c);
      if (sc <= top || !accept(Eigen::Vector2d(x0 + c + h, y0 + r + h))) continue;
      top = sc;
      at = {c, r};
    }
  if (!(top > *best)) return false;
  *best = top;
  const Eigen::Vector2d peak = landmarks::subPixelPeak(score, at);
  *uv = {x0 + peak.x() + h, y0 + peak.y() + h};
  return true;
}

// Throws unless the inputs of trackFeature agree with each other.
void checkTrackingInput(const std::vector<cv::Mat>& images,
                        const std::vector<Eigen::Vector2d>& poses,
                        const std::vector<std::vector<int>>& neighbours, int bootstrap,
                        const TrackingGeometry* geometry) {
  const int n = static_cast<int>(images.size());
  if (static_cast<int>(poses.size()) != n || static_cast<int>(neighbours.size()) != n) {
    throw std::invalid_argument("trackFeature: images, poses and neighbours differ in number");
  }
  if (geometry && (static_cast<int>(geometry->headings.size()) != n || !geometry->camera.valid() ||
                   !(geometry->min_depth_m > 0.0) || !(geometry->band_px >= 0.0))) {
    throw std::invalid_argument(
        "trackFeature: geometry needs one heading per image, a valid "
        "camera, min_depth_m > 0 and band_px >= 0");
  }
  if (bootstrap < 0 || bootstrap >= n) throw std::invalid_argument("trackFeature: bad bootstrap");
}

// The best match of one image so far.
struct MatchResult {
  double correlation = -2.0;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  double scale = 1.0;  // the template's
};

// The part of an epipolar ray searched, in inverse depth [w_lo, w_hi] (empty when w_hi <
// w_lo), cut into pieces over which the depth ratio (hence the template's scale) changes by at
// most kScaleStep when templates are rescaled.
struct InverseDepthPieces {
  double w_lo = 0.0, w_hi = 0.0;
  int pieces = 1;
};

InverseDepthPieces searchedPieces(const EpipolarRay& ray, double min_depth_m, bool rescale) {
  InverseDepthPieces r;
  r.w_hi = ray.maxInverseDepth(min_depth_m);
  if (!rescale) return r;
  // 1 / scale is linear in w: keep the part where the scale is within kMaxScale.
  const double al = ray.alpha(), be = ray.beta();
  if (std::abs(be) > 1e-12) {
    const double w_a = (al - 1.0 / kMaxScale) / be, w_b = (al - kMaxScale) / be;
    r.w_lo = std::max(r.w_lo, std::min(w_a, w_b));
    r.w_hi = std::min(r.w_hi, std::max(w_a, w_b));
  } else if (!(al > 1.0 / kMaxScale && al < kMaxScale)) {
    r.w_hi = -1.0;
  }
  if (r.w_hi >= r.w_lo) {
    const double change = std::abs(std::log(ray.scale(r.w_hi) / ray.scale(r.w_lo)));
    r.pieces = std::max(1, static_cast<int>(std::ceil(change / std::log(kScaleStep))));
  }
  return r;
}

// Searches `image` in the band around the epipolar segment of `nearest` (matched in `from`),
// piece by piece, each with the template scaled by its depth ratio when `rescale`.
void searchEpipolarBand(const cv::Mat& image, const cv::Mat& from, const TrackObservation& nearest,
                        const EpipolarRay& ray, const TrackingGeometry& geometry, bool rescale,
                        int h, MatchResult* best) {
  const InverseDepthPieces r = searchedPieces(ray, geometry.min_depth_m, rescale);
  for (int k = 0; k < r.pieces && r.w_hi >= r.w_lo; ++k) {
    const double wa = r.w_lo + (r.w_hi - r.w_lo) * k / r.pieces,
                 wb = r.w_lo + (r.w_hi - r.w_lo) * (k + 1) / r.pieces;
    Eigen::Vector2d seg_a, seg_b;
    if (!ray.at(wa, &seg_a)) continue;
    if (!ray.at(wb, &seg_b)) seg_b = seg_a;
    const double sc = rescale ? std::sqrt(ray.scale(wa) * ray.scale(wb)) : 1.0;
    const cv::Mat templ = scaledPatch(from, nearest.uv, h, sc);
    const double m = geometry.band_px + h + 1;
    const auto inBand = [&](const Eigen::Vector2d& q) {
      return segmentDistance(q, seg_a, seg_b) <= geometry.band_px;
    };
    if (bestMatch(image, static_cast<int>(std::floor(std::min(seg_a.x(), seg_b.x()) - m)),
                  static_cast<int>(std::floor(std::min(seg_a.y(), seg_b.y()) - m)),
                  static_cast<int>(std::ceil(std::max(seg_a.x(), seg_b.x()) + m)) + 1,
                  static_cast<int>(std::ceil(std::max(seg_a.y(), seg_b.y()) + m)) + 1, templ,
                  inBand, &best->correlation, &best->uv))
      best->scale = sc;
  }
}

// Searches `image` for `templ` within `radius` px of the prediction.
void searchAroundPrediction(const cv::Mat& image, const cv::Mat& templ, const Eigen::Vector2d& pred,
                            int radius, int h, MatchResult* best) {
  const int cx = static_cast<int>(std::lround(pred.x())),
            cy = static_cast<int>(std::lround(pred.y()));
  bestMatch(
      image, cx - h - radius, cy - h - radius, cx + h + radius + 1, cy + h + radius + 1, templ,
      [](const Eigen::Vector2d&) { return true; }, &best->correlation, &best->uv);
}

// Grows one track over the pose-space neighbour graph, nearest first (see trackFeature).
class TrackGrower {
 public:
  TrackGrower(const std::vector<cv::Mat>& images, const std::vector<Eigen::Vector2d>& poses,
              const std::vector<std::vector<int>>& neighbours, int bootstrap,
              const landmarks::TrackingParams& p, const TrackingGeometry* geometry)
      : images_(images),
        poses_(poses),
        neighbours_(neighbours),
        bootstrap_(bootstrap),
        p_(p),
        geometry_(geometry),
        rescale_(geometry && geometry->scale_templates),
        size_(images[bootstrap].size()),
        state_(images.size(), kUnseen),
        obs_(images.size()) {
    track_.bootstrap = bootstrap;
  }

  Track grow(const Eigen::Vector2d& start_uv) {
    accept({bootstrap_, start_uv, 1.0});
    while (!frontier_.empty()) {
      const int j = frontier_.top().second;
      frontier_.pop();
      if (state_[j] != kUnseen) continue;
      const std::optional<TrackObservation> o = match(j);
      if (o) accept(*o);
    }
    return std::move(track_);
  }

 private:
  enum State : char { kUnseen, kMatched, kFailed };

  void accept(const TrackObservation& o) {
    obs_[o.image] = o;
    state_[o.image] = kMatched;
    track_.observations.push_back(o);
    // The feature's scale changes with its depth (a step towards a wall 0.9 m ahead enlarges
    // it by 1.7 at 40 cm spacing): with the geometry, templates are resampled by the depth
    // ratio.
    if (rescale_) rays_.add(o.uv, poses_[o.image], geometry_->headings[o.image], geometry_->camera);
    propose(o.image);
  }

  // The frontier is ordered by pose distance to the neighbour that proposed it (ties: nearer
  // the bootstrap first), so the track grows through its nearest neighbours.
  void propose(int from) {
    const size_t k_grow = static_cast<size_t>(p_.neighbours);
    for (size_t m = 0; m < std::min(k_grow, neighbours_[from].size()); ++m) {
      const int j = neighbours_[from][m];
      if (state_[j] != kUnseen) continue;
      const double key =
          (poses_[j] - poses_[from]).norm() + 1e-3 * (poses_[j] - poses_[bootstrap_]).norm();
      frontier_.push({key, j});
    }
  }

  // The match of image j from its matched neighbours; none when it is not found (j is then
  // not tried again).
  std::optional<TrackObservation> match(int j) {
    std::vector<TrackObservation*> matched;
    for (int k : neighbours_[j])
      if (state_[k] == kMatched) matched.push_back(&obs_[k]);
    if (matched.empty()) return std::nullopt;  // cannot happen: it was proposed by a match
    bool determined = false;
    const Eigen::Vector2d pred = predictUv(poses_, matched, j, &determined);
    const int radius = determined ? p_.search_radius : p_.wide_search_radius;
    // The template: the patch at the nearest matched neighbour's match.
    const TrackObservation* nearest = matched[0];
    for (const auto* o : matched)
      if ((poses_[o->image] - poses_[j]).squaredNorm() <
          (poses_[nearest->image] - poses_[j]).squaredNorm())
        nearest = o;
    state_[j] = kFailed;
    if (images_[j].size() != size_) return std::nullopt;
    const cv::Mat& from = images_[nearest->image];
    const int h = p_.patch_half;
    MatchResult best;
    // While the local fit is underdetermined: the band around the epipolar segment from the
    // template's image (unless the whole ray is behind the new camera).
    std::optional<EpipolarRay> epipolar;
    if (!determined && geometry_) {
      epipolar.emplace(nearest->uv, poses_[nearest->image], geometry_->headings[nearest->image],
                       poses_[j], geometry_->headings[j], geometry_->camera);
      Eigen::Vector2d far_end;
      if (!epipolar->at(0.0, &far_end)) epipolar.reset();
    }
    if (epipolar) {
      searchEpipolarBand(images_[j], from, *nearest, *epipolar, *geometry_, rescale_, h, &best);
    } else {
      if (pred.x() < h || pred.y() < h || pred.x() > size_.width - 1 - h ||
          pred.y() > size_.height - 1 - h) {
        return std::nullopt;  // the landmark leaves the field of view
      }
      if (rescale_) best.scale = depthRatio(*nearest, j);
      searchAroundPrediction(images_[j], scaledPatch(from, nearest->uv, h, best.scale), pred,
                             radius, h, &best);
    }
    if (!(best.correlation >= p_.min_correlation)) return std::nullopt;
    return TrackObservation{j, best.uv, best.correlation, best.scale};
  }

  // The template's scale for image j: the depth ratio of the point the matched rays intersect
  // in (1 without baseline).
  double depthRatio(const TrackObservation& nearest, int j) const {
    Eigen::Vector3d P;
    if (!rays_.point(&P)) return 1.0;
    const double dn = depthAlongAxis(P, poses_[nearest.image], geometry_->headings[nearest.image]);
    const double dj = depthAlongAxis(P, poses_[j], geometry_->headings[j]);
    if (dn > 0.0 && dj > 0.0) return std::clamp(dn / dj, 1.0 / kMaxScale, kMaxScale);
    return 1.0;
  }

  const std::vector<cv::Mat>& images_;
  const std::vector<Eigen::Vector2d>& poses_;
  const std::vector<std::vector<int>>& neighbours_;
  const int bootstrap_;
  const landmarks::TrackingParams& p_;
  const TrackingGeometry* geometry_;
  const bool rescale_;
  const cv::Size size_;
  std::vector<State> state_;
  std::vector<TrackObservation> obs_;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> frontier_;
  RayIntersection rays_;
  Track track_;
};

}  // namespace

Track trackFeature(const std::vector<cv::Mat>& images, const std::vector<Eigen::Vector2d>& poses,
                   const std::vector<std::vector<int>>& neighbours, int bootstrap,
                   const Eigen::Vector2d& start_uv, const landmarks::TrackingParams& p,
                   const TrackingGeometry* geometry) {
  checkTrackingInput(images, poses, neighbours, bootstrap, geometry);
  return TrackGrower(images, poses, neighbours, bootstrap, p, geometry).grow(start_uv);
}

}  // namespace tether::learning
