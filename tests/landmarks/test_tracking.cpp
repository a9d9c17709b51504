#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "common/angle.h"
#include "landmarks/attention.h"
#include "landmarks/landmark_tracker.h"
#include "landmarks/map_learner.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"

using namespace tether::landmarks;
using tether::common::Pose2;

namespace {

CameraInfo cameraInfo(const tether::sim::CameraModel& m) {
  // The simulator's camera is a centred pinhole with square pixels.
  return CameraInfo::fromHfov(m.width, m.height, m.hfov);
}

// The 3-D point a pixel sees, if it lies on a wall (not a box, floor or ceiling): the ground
// truth that a tracked feature must follow.
std::optional<Eigen::Vector3d> wallPointAt(const tether::sim::World& w, const Pose2& cam,
                                           const tether::sim::CameraModel& m,
                                           const Eigen::Vector2d& uv, int* wall = nullptr) {
  const CameraInfo c = cameraInfo(m);
  const double alpha = std::atan2(-(uv.x() - c.cx), c.fx);
  const Eigen::Vector2d o(cam.x, cam.y);
  const Eigen::Vector2d d(std::cos(cam.theta + alpha), std::sin(cam.theta + alpha));
  const auto segs = w.blockingSegments();
  double best = std::numeric_limits<double>::infinity();
  int hit = -1;
  for (size_t i = 0; i < segs.size(); ++i) {
    const Eigen::Vector2d a = segs[i].first, e = segs[i].second - segs[i].first;
    Eigen::Matrix2d A;
    A << d, -e;
    if (std::abs(A.determinant()) < 1e-12) continue;
    const Eigen::Vector2d ts = A.inverse() * (a - o);
    if (ts(0) > 1e-6 && ts(1) >= 0.0 && ts(1) <= 1.0 && ts(0) < best) {
      best = ts(0);
      hit = static_cast<int>(i);
    }
  }
  if (hit < 0 || hit >= static_cast<int>(w.walls.size())) return std::nullopt;
  const double depth = best * std::cos(alpha);
  const double z = m.height_m - (uv.y() - c.cy) / c.fy * depth;
  if (z < 0.05 || z > w.walls[hit].height - 0.05) return std::nullopt;
  const Eigen::Vector2d p = o + best * d;
  if (wall) *wall = hit;
  return Eigen::Vector3d(p.x(), p.y(), z);
}

struct RenderedGrid {
  tether::sim::World world;
  std::vector<cv::Mat> images;
  std::vector<Pose2> poses;
};

// n x n poses over [x0, x1] x [y0, y1] at heading theta (+ optional jitter), rendered.
RenderedGrid renderGrid(int n, double x0, double x1, double y0, double y1, double theta,
                        double jitter, uint64_t seed) {
  RenderedGrid g{tether::sim::loadWorld("tiny"), {}, {}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-jitter, jitter);
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const Pose2 p(x0 + (x1 - x0) * ix / (n - 1), y0 + (y1 - y0) * iy / (n - 1),
                    theta + (jitter > 0 ? j(rng) : 0.0));
      g.poses.push_back(p);
      g.images.push_back(tether::sim::renderCamera(g.world, p, g.world.explorer_camera, {},
                                                   tether::sim::RenderEffects{}, nullptr));
    }
  return g;
}

}  // namespace

TEST_CASE("tracking follows a known feature across rendered views", "[tracking]") {
  const RenderedGrid g = renderGrid(7, 0.7, 1.3, 0.7, 1.3, 0.0, 0.0, 1);
  const auto& model = g.world.explorer_camera;
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : g.poses) xy.push_back(p.translation());
  TrackingParams tp;
  const auto nb = poseNeighbours(xy, tp);
  REQUIRE(nb[24].size() == 20);  // the grid's centre: everything within 2.5 steps
  for (int m = 0; m < 8; ++m) CHECK((xy[nb[24][m]] - xy[24]).norm() < 0.1 * 1.5);  // ring first
  const int boot = bootstrapIndex(xy);
  CHECK(boot == 24);
  const auto cands = detectCandidates(g.images[boot], AttentionParams{});
  REQUIRE(cands.size() >= 5);

  int checked = 0;
  for (const Candidate& c : cands) {
    int wall = -1;
    const auto P = wallPointAt(g.world, g.poses[boot], model, c.uv, &wall);
    if (!P) continue;
    // Away from occluding edges: the whole patch lies on the same wall.
    bool interior = true;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -10),
                                    Eigen::Vector2d(-10, 10), Eigen::Vector2d(10, 10)}) {
      int other = -1;
      interior = interior && wallPointAt(g.world, g.poses[boot], model, c.uv + d, &other) &&
                 other == wall;
    }
    if (!interior) continue;
    const auto back = tether::sim::projectPoint(g.poses[boot], model, *P);
    REQUIRE(back);
    REQUIRE((*back - c.uv).norm() < 1e-6);  // the ground truth is self-consistent
    const Track t = trackFeature(g.images, xy, nb, boot, c.uv, tp);
    int good = 0, total = 0;
    double sum = 0.0;
    for (const auto& o : t.observations) {
      const auto truth = tether::sim::projectPoint(g.poses[o.image], model, *P);
      REQUIRE(truth);
      // Compare only where the point is in sight (a box may hide it).
      const Eigen::Vector2d cam = g.poses[o.image].translation();
      const Eigen::Vector2d near = P->head<2>() + 0.01 * (cam - P->head<2>()).normalized();
      if (!g.world.lineOfSight(cam, near)) continue;
      const double e = (*truth - o.uv).norm();
      sum += e;
      good += e < 1.5;
      ++total;
    }
    INFO("candidate at " << c.uv.transpose() << " on the wall at " << P->transpose() << ": "
                         << total << " matches, mean error " << sum / total << " px");
    // The view changes by up to ~0.4 m: the feature stays in sight in most views.
    CHECK(total >= 30);
    // Template chaining drifts a little under the scale change (up to ~30%): a feature's
    // appearance centre is not exactly a fixed 3-D point. Wrong matches would be off by far more.
    CHECK(good >= 0.8 * total);
    CHECK(sum / total < 1.0);
    if (++checked == 4) break;
  }
  CHECK(checked == 4);
}

TEST_CASE("a track stops where the correlation falls under the threshold", "[tracking]") {
  RenderedGrid g = renderGrid(5, 0.8, 1.2, 0.8, 1.2, 0.0, 0.0, 1);
  std::vector<Eigen::Vector2d> xy;
  for (const auto& p : g.poses) xy.push_back(p.translation());
  TrackingParams tp;
  const auto nb = poseNeighbours(xy, tp);
  const int boot = bootstrapIndex(xy);
  const auto cands = detectCandidates(g.images[boot], AttentionParams{});
  REQUIRE(!cands.empty());
  const Track full = trackFeature(g.images, xy, nb, boot, cands[0].uv, tp);
  CHECK(full.observations.size() >= 20);
  // Blank out the right half of the grid (ix >= 3): nothing correlates there.
  for (int i = 0; i < 25; ++i)
    if (i % 5 >= 3) g.images[i] = cv::Mat(g.images[i].size(), CV_8UC1, cv::Scalar(90));
  const Track cut = trackFeature(g.images, xy, nb, boot, cands[0].uv, tp);
  for (const auto& o : cut.observations) CHECK(o.image % 5 < 3);
  CHECK(cut.observations.size() >= 10);
  for (const auto& o : cut.observations) CHECK(o.correlation >= tp.min_correlation);
}

TEST_CASE("learned models predict where a landmark appears at new poses", "[tracking][learn]") {
  // Headings jittered by up to 3 degrees, as a tracker-corrected pose would be: the models
  // are learned at the group's reference heading and turned to any heading.
  const RenderedGrid g = renderGrid(9, 0.6, 1.4, 0.6, 1.4, 0.0, tether::common::deg2rad(3), 3);
  TrainingSet set;
  for (size_t i = 0; i < g.images.size(); ++i) {
    TrainingImage ti;
    ti.image = g.images[i];
    ti.pose = g.poses[i];
    ti.heading_id = 0;
    set.images.push_back(ti);
  }
  const CameraInfo cam = cameraInfo(g.world.explorer_camera);
  LearnParams p;
  const LearnResult res = learnMap(set, groupByHeading(set.images), cam, p);
  REQUIRE(res.map.headings.size() == 1);
  const HeadingStats& st = res.stats[0];
  const HeadingMap& hm = res.map.headings[0];
  INFO("prototypes " << st.prototypes << " tracked " << st.tracked << " kept " << st.kept);
  CHECK(st.kept >= 8);
  CHECK(hm.training_images == 81);

  // Held-out poses between the grid points, at other headings.
  const auto& model = g.world.explorer_camera;
  const Pose2 boot = set.images[st.bootstrap].pose;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.7, 1.3), th(-0.05, 0.05);
  std::vector<Pose2> held;
  std::vector<cv::Mat> held_images;
  for (int k = 0; k < 12; ++k) {
    held.emplace_back(u(rng), u(rng), th(rng));
    held_images.push_back(tether::sim::renderCamera(g.world, held.back(), model, {},
                                                    tether::sim::RenderEffects{}, nullptr));
  }
  // (1) Where the tracker finds the landmark in the new image (the nearest template, matched
  // around the prediction): what the localizer relies on.
  std::vector<double> found_err, good_err, normalized;
  const int h = res.map.tracking.patch_half, r = res.map.tracking.search_radius;
  for (const LandmarkModel& lm : hm.landmarks) {
    for (size_t k = 0; k < held.size(); ++k) {
      const Pose2& q = held[k];
      if (lm.distanceToSupport(q.x, q.y) > 0.1) continue;
      const Eigen::Vector2d pred = lm.predict(q.x, q.y, q.theta, nullptr);
      const cv::Rect win(static_cast<int>(std::lround(pred.x())) - h - r,
                         static_cast<int>(std::lround(pred.y())) - h - r, 2 * (h + r) + 1,
                         2 * (h + r) + 1);
      if ((win & cv::Rect(0, 0, 320, 240)) != win) continue;
      cv::Mat score;
      cv::matchTemplate(held_images[k](win), lm.nearestTemplate(q.x, q.y).patch, score,
                        cv::TM_CCOEFF_NORMED);
      double best;
      cv::Point at;
      cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
      if (best < 0.8) continue;
      found_err.push_back((Eigen::Vector2d(win.x + at.x + h, win.y + at.y + h) - pred).norm());
      if (lm.cvRmsPx() < 1.5) good_err.push_back(found_err.back());
      // In units of the landmark's own a-priori spread (plus the integer-pixel rounding here).
      normalized.push_back(found_err.back() / std::hypot(lm.cvRmsPx(), 0.4));
    }
  }
  REQUIRE(found_err.size() >= 40);
  REQUIRE(good_err.size() >= 20);
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  INFO("found vs predicted: median " << pct(found_err, 0.5) << " px, 90% " << pct(found_err, 0.9)
                                     << " px over " << found_err.size() << "; landmarks with C < "
                                     "1.5 px: 90% " << pct(good_err, 0.9) << " px; normalized 90% "
                                     << pct(normalized, 0.9));
  CHECK(pct(found_err, 0.5) < 1.0);
  CHECK(pct(good_err, 0.9) < 2.0);
  // C is an honest a-priori utility: errors scale with it.
  CHECK(pct(normalized, 0.9) < 3.0);

  // (2) Against the projection of the 3-D wall point each prototype sees (interior features
  // only): the physics, up to the small drift of template chaining under scale change.
  int compared = 0;
  std::vector<double> errors;
  for (const LandmarkModel& lm : hm.landmarks) {
    int wall = -1;
    const auto P = wallPointAt(g.world, boot, model, lm.prototype_uv, &wall);
    if (!P) continue;
    bool interior = true;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -10),
                                     Eigen::Vector2d(-10, 10), Eigen::Vector2d(10, 10)}) {
      int other = -1;
      interior = interior && wallPointAt(g.world, boot, model, lm.prototype_uv + d, &other) &&
                 other == wall;
    }
    if (!interior) continue;
    for (const Pose2& q : held) {
      const auto truth = tether::sim::projectPoint(q, model, *P);
      if (!truth || truth->x() < 10 || truth->x() > 310) continue;
      if (lm.distanceToSupport(q.x, q.y) > 0.1) continue;
      errors.push_back((lm.predict(q.x, q.y, q.theta, nullptr) - *truth).norm());
    }
    ++compared;
  }
  REQUIRE(compared >= 4);
  REQUIRE(errors.size() >= 20);
  std::sort(errors.begin(), errors.end());
  INFO("vs 3-D truth: median " << errors[errors.size() / 2] << " px over " << errors.size());
  CHECK(errors[errors.size() / 2] < 1.5);
}
