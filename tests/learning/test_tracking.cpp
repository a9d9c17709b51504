#include <Eigen/LU>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <sstream>

#include "common/angle.h"
#include "landmarks/attention.h"
#include "learning/landmark_tracker.h"
#include "learning/learning_report.h"
#include "learning/map_learner.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"

using namespace tether::landmarks;
using namespace tether::learning;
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

// The wall point at uv when the whole patch around it lies on that same wall (away from
// occluding edges), else nullopt.
std::optional<Eigen::Vector3d> interiorWallPointAt(const tether::sim::World& w, const Pose2& cam,
                                                   const tether::sim::CameraModel& m,
                                                   const Eigen::Vector2d& uv) {
  int wall = -1;
  const auto P = wallPointAt(w, cam, m, uv, &wall);
  if (!P) return std::nullopt;
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -10),
                                   Eigen::Vector2d(-10, 10), Eigen::Vector2d(10, 10)}) {
    int other = -1;
    if (!wallPointAt(w, cam, m, uv + d, &other) || other != wall) return std::nullopt;
  }
  return P;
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

// The grid's images as one heading group (id 0) of a training set.
TrainingSet trainingSetOf(const RenderedGrid& g) {
  TrainingSet set;
  for (size_t i = 0; i < g.images.size(); ++i) {
    TrainingImage ti;
    ti.image = g.images[i];
    ti.pose = g.poses[i];
    ti.heading_id = 0;
    set.images.push_back(ti);
  }
  return set;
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
    // Away from occluding edges: the whole patch lies on the same wall.
    const auto P = interiorWallPointAt(g.world, g.poses[boot], model, c.uv);
    if (!P) continue;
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

TEST_CASE("the epipolar segment holds a point's image from any depth", "[tracking][epipolar]") {
  const auto world = tether::sim::loadWorld("tiny");
  const auto& model = world.explorer_camera;
  const CameraInfo cam = cameraInfo(model);
  const Pose2 a(1.0, 1.0, 0.1), b(1.2, 0.85, 0.1 + tether::common::deg2rad(2.0));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> lateral(-0.5, 0.5), height(-0.3, 0.3),
      depth_inv(1.0 / 20.0, 1.0 / 0.35);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    // A point ahead of camera a, at depths from 0.35 m to 20 m.
    const double z = 1.0 / depth_inv(rng), x = lateral(rng) * z, h = height(rng) * z;
    const Eigen::Vector3d P(a.x + z * std::cos(a.theta) + x * std::sin(a.theta),
                            a.y + z * std::sin(a.theta) - x * std::cos(a.theta),
                            model.height_m + h);
    const auto ua = tether::sim::projectPoint(a, model, P),
               ub = tether::sim::projectPoint(b, model, P);
    if (!ua || !ub) continue;
    Eigen::Vector2d far, near;
    REQUIRE(epipolarSegment(*ua, a.translation(), a.theta, b.translation(), b.theta, cam, 0.3, &far,
                            &near));
    const Eigen::Vector2d ab = near - far;
    const double t = std::clamp((*ub - far).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    INFO("depth " << z << " m: seen at " << ub->transpose() << ", segment " << far.transpose()
                  << " - " << near.transpose());
    CHECK((*ub - (far + t * ab)).norm() < 0.05);
    ++checked;
  }
  CHECK(checked > 100);
  // Straight ahead at infinity: only the turn moves it (2 degrees, f tan 2deg to the right).
  Eigen::Vector2d far, near;
  REQUIRE(epipolarSegment(Eigen::Vector2d(cam.cx, cam.cy), a.translation(), a.theta,
                          b.translation(), b.theta, cam, 0.3, &far, &near));
  CHECK(far.x() - cam.cx == Approx(cam.fx * std::tan(tether::common::deg2rad(2.0))).margin(1e-6));
}

TEST_CASE("the epipolar search tracks sideways steps that the wide window misses",
          "[tracking][epipolar]") {
  // 25 cm steps looking at tiny's east wall 0.8 to 1.8 m ahead: a sideways step moves a
  // feature by 40 to 90 px, beyond the 30 px wide window of the first steps.
  const RenderedGrid g = renderGrid(5, 0.7, 1.7, 0.5, 1.5, 0.0, 0.0, 1);
  const auto& model = g.world.explorer_camera;
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> headings;
  for (const auto& p : g.poses) {
    xy.push_back(p.translation());
    headings.push_back(p.theta);
  }
  TrackingParams tp;
  const auto nb = poseNeighbours(xy, tp);
  const int boot = bootstrapIndex(xy);
  TrackingGeometry geo;
  geo.camera = cameraInfo(model);
  geo.headings = headings;
  const auto cands = detectCandidates(g.images[boot], AttentionParams{});
  REQUIRE(cands.size() >= 5);
  double with = 0.0, without = 0.0;
  int compared = 0, good = 0;
  std::vector<double> errs;
  for (const Candidate& c : cands) {
    const Track plain = trackFeature(g.images, xy, nb, boot, c.uv, tp);
    const Track epi = trackFeature(g.images, xy, nb, boot, c.uv, tp, &geo);
    without += plain.observations.size();
    with += epi.observations.size();
    // Where the feature is inside a wall (not on an occluding edge), the epipolar matches
    // follow its projection wherever it is in sight.
    const auto P = interiorWallPointAt(g.world, g.poses[boot], model, c.uv);
    if (!P) continue;
    for (const auto& o : epi.observations) {
      const auto truth = tether::sim::projectPoint(g.poses[o.image], model, *P);
      const Eigen::Vector2d at = g.poses[o.image].translation();
      const Eigen::Vector2d near = P->head<2>() + 0.01 * (at - P->head<2>()).normalized();
      if (!truth || !g.world.lineOfSight(at, near)) continue;
      ++compared;
      good += (*truth - o.uv).norm() < 2.0;
      errs.push_back((*truth - o.uv).norm());
    }
  }
  INFO("mean track length " << without / cands.size() << " without, " << with / cands.size()
                            << " with the epipolar search; " << good << " of " << compared
                            << " matches within 2 px of the wall point");
  std::sort(errs.begin(), errs.end());
  CHECK(with > 1.5 * without);
  REQUIRE(compared >= 20);
  // A few matches jump to a look-alike (the learner's LOO test removes such observations).
  CHECK(errs[errs.size() / 2] < 1.0);
  CHECK(good >= 0.8 * compared);
}

TEST_CASE("templates scaled by the depth ratio track steps towards a wall", "[tracking][scale]") {
  // 40 cm spacing facing tiny's east wall 0.6 to 1.4 m ahead, starting next to it (as a later
  // bootstrap image does): a step back shrinks a wall feature to 0.6 times its size, and the
  // unscaled 17 px patch no longer correlates.
  const RenderedGrid g = [] {
    RenderedGrid r{tether::sim::loadWorld("tiny"), {}, {}};
    for (double y : {0.2, 0.6, 1.0})
      for (double x : {1.1, 1.5, 1.9}) {
        r.poses.emplace_back(x, y, 0.0);
        r.images.push_back(tether::sim::renderCamera(r.world, r.poses.back(),
                                                     r.world.explorer_camera, {},
                                                     tether::sim::RenderEffects{}, nullptr));
      }
    return r;
  }();
  const auto& model = g.world.explorer_camera;
  std::vector<Eigen::Vector2d> xy;
  TrackingGeometry geo;
  geo.camera = cameraInfo(model);
  geo.scale_templates = true;
  for (const auto& p : g.poses) {
    xy.push_back(p.translation());
    geo.headings.push_back(p.theta);
  }
  TrackingParams tp;
  const auto nb = poseNeighbours(xy, tp);
  const int boot = 5;  // (1.9, 0.6), 0.6 m from the wall
  const auto cands = detectCandidates(g.images[boot], AttentionParams{});
  REQUIRE(cands.size() >= 5);
  TrackingGeometry plain = geo;
  plain.scale_templates = false;
  // Matches within 2 px of the wall point's projection, with and without scaling.
  int right_plain = 0, right_scaled = 0, wrong_scaled = 0, wrong_plain = 0, features = 0;
  double min_scale = 1.0;
  std::vector<double> errs;
  for (const Candidate& c : cands) {
    const auto P = interiorWallPointAt(g.world, g.poses[boot], model, c.uv);
    if (!P) continue;
    ++features;
    auto right = [&](const Track& t, bool record) {
      int n = 0;
      for (const auto& o : t.observations) {
        const auto truth = tether::sim::projectPoint(g.poses[o.image], model, *P);
        const Eigen::Vector2d cam = g.poses[o.image].translation();
        const Eigen::Vector2d near = P->head<2>() + 0.01 * (cam - P->head<2>()).normalized();
        if (!truth || !g.world.lineOfSight(cam, near)) continue;
        const double e = (*truth - o.uv).norm();
        n += e < 2.0;
        if (!record) wrong_plain += e >= 2.0;
        if (record) {
          errs.push_back(e);
          wrong_scaled += e >= 2.0;
          min_scale = std::min(min_scale, o.scale);
        }
      }
      return n;
    };
    right_plain += right(trackFeature(g.images, xy, nb, boot, c.uv, tp, &plain), false);
    right_scaled += right(trackFeature(g.images, xy, nb, boot, c.uv, tp, &geo), true);
  }
  REQUIRE(features >= 5);
  std::sort(errs.begin(), errs.end());
  INFO(features << " wall features: " << right_plain << " right matches unscaled, " << right_scaled
                << " scaled (" << wrong_plain << " and " << wrong_scaled
                << " wrong); smallest scale " << min_scale << ", median error "
                << errs[errs.size() / 2] << " px");
  CHECK(right_scaled >= 1.3 * right_plain);
  CHECK(min_scale < 0.7);
  CHECK(wrong_scaled <= 0.1 * errs.size());
  CHECK(errs[errs.size() / 2] < 1.0);
}

TEST_CASE("a scaled patch samples the image about its centre", "[tracking][scale]") {
  // A linear ramp: the patch scaled by s has the slope divided by s and the same centre value.
  cv::Mat ramp(60, 80, CV_8UC1);
  for (int r = 0; r < ramp.rows; ++r)
    for (int c = 0; c < ramp.cols; ++c) ramp.at<uchar>(r, c) = static_cast<uchar>(2 * c + r);
  const Eigen::Vector2d at(40.0, 30.0);
  for (double s : {0.5, 1.0, 2.0}) {
    const cv::Mat p = scaledPatch(ramp, at, 8, s);
    REQUIRE(p.rows == 17);
    REQUIRE(p.cols == 17);
    CHECK(p.at<uchar>(8, 8) == 2 * 40 + 30);
    CHECK(p.at<uchar>(8, 16) - p.at<uchar>(8, 0) == Approx(2.0 * 16 / s).margin(1.0));
    CHECK(p.at<uchar>(16, 8) - p.at<uchar>(0, 8) == Approx(16 / s).margin(1.0));
  }
}

TEST_CASE("bootstrap images are added where the landmarks do not reach", "[tracking][learn]") {
  // 2.5 m x 2 m of the lab at 25 cm, looking north: one bootstrap image's features are not in
  // view from the whole area (near the wall the view narrows).
  const auto world = tether::sim::loadWorld("lab");
  const CameraInfo cam = cameraInfo(world.explorer_camera);
  TrainingSet set;
  for (int iy = 0; iy < 9; ++iy)
    for (int ix = 0; ix < 11; ++ix) {
      TrainingImage ti;
      ti.pose = Pose2(1.5 + 0.25 * ix, 2.0 + 0.25 * iy, tether::common::kPi / 2);
      if (world.clearance(ti.pose.translation()) < 0.35 || world.insideBox(ti.pose.translation()))
        continue;
      ti.image = tether::sim::renderCamera(world, ti.pose, world.explorer_camera, {},
                                           tether::sim::RenderEffects{}, nullptr);
      ti.heading_id = 1;
      set.images.push_back(ti);
    }
  const auto groups = groupByHeading(set.images);
  // Images seen by at least 5 kept landmarks.
  auto covered = [&](const LearnResult& r) {
    const HeadingStats& st = r.stats[0];
    std::vector<int> seen(st.images, 0);
    for (const auto& d : st.landmarks)
      if (d.kept)
        for (const auto& o : st.tracks[d.id].observations) ++seen[o.image];
    return static_cast<int>(std::count_if(seen.begin(), seen.end(), [](int s) { return s >= 5; }));
  };
  LearnParams one;
  one.max_bootstraps = 1;
  const LearnResult single = learnMap(set, groups, cam, one);
  const LearnResult many = learnMap(set, groups, cam, LearnParams{});
  const HeadingStats& st = many.stats[0];
  INFO(set.images.size() << " images; one bootstrap: " << single.map.landmarkCount()
                         << " landmarks, " << covered(single) << " images covered; "
                         << st.bootstraps.size() << " bootstraps: " << many.map.landmarkCount()
                         << " landmarks, " << covered(many) << " covered");
  CHECK(single.stats[0].bootstraps.size() == 1);
  CHECK(st.bootstraps.size() > 1);
  CHECK(st.bootstraps.front() == st.bootstrap);
  // No image is a bootstrap twice.
  std::vector<int> b = st.bootstraps;
  std::sort(b.begin(), b.end());
  CHECK(std::adjacent_find(b.begin(), b.end()) == b.end());
  CHECK(covered(many) >= covered(single) + static_cast<int>(set.images.size()) / 5);
  CHECK(covered(many) >= 0.8 * set.images.size());
}

TEST_CASE("learned models predict where a landmark appears at new poses", "[tracking][learn]") {
  // Headings jittered by up to 3 degrees, as a tracker-corrected pose would be: the models
  // are learned at the group's reference heading and turned to any heading.
  const RenderedGrid g = renderGrid(9, 0.6, 1.4, 0.6, 1.4, 0.0, tether::common::deg2rad(3), 3);
  const TrainingSet set = trainingSetOf(g);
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
      const double err = (Eigen::Vector2d(win.x + at.x + h, win.y + at.y + h) - pred).norm();
      // In units of the landmark's own a-priori spread (plus the integer-pixel rounding here).
      normalized.push_back(err / std::hypot(lm.cvRmsPx(), 0.4));
      // Absolute errors of the models the old selection kept (C under 4 px): the learner also
      // keeps landmarks of larger C that move fast in the image (small error in pose units).
      if (lm.cvRmsPx() > 4.0) continue;
      found_err.push_back(err);
      if (lm.cvRmsPx() < 1.5) good_err.push_back(found_err.back());
    }
  }
  REQUIRE(found_err.size() >= 40);
  REQUIRE(good_err.size() >= 20);
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * (v.size() - 1))];
  };
  INFO("found vs predicted: median " << pct(found_err, 0.5) << " px, 90% " << pct(found_err, 0.9)
                                     << " px over " << found_err.size()
                                     << "; landmarks with C < "
                                        "1.5 px: 90% "
                                     << pct(good_err, 0.9) << " px; normalized 90% "
                                     << pct(normalized, 0.9));
  CHECK(pct(found_err, 0.5) < 1.0);
  CHECK(pct(good_err, 0.9) < 2.0);
  // C is an honest a-priori utility: errors scale with it.
  CHECK(pct(normalized, 0.9) < 3.0);

  // (2) Against the projection of the 3-D wall point each landmark's first template sees
  // (interior features only): the physics, up to the small drift of template chaining under
  // scale change. Landmarks start from different bootstrap images; the first template is where
  // the model's first observation was seen from.
  int compared = 0;
  std::vector<double> errors;
  for (const LandmarkModel& lm : hm.landmarks) {
    if (lm.cvRmsPx() > 4.0) continue;  // as above: the models of small C
    const LandmarkTemplate& t0 = lm.templates.front();
    const Pose2 from(t0.x, t0.y, t0.theta);
    int wall = -1;
    const auto P = wallPointAt(g.world, from, model, t0.uv, &wall);
    if (!P) continue;
    bool interior = true;
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -10),
                                     Eigen::Vector2d(-10, 10), Eigen::Vector2d(10, 10)}) {
      int other = -1;
      interior = interior && wallPointAt(g.world, from, model, t0.uv + d, &other) && other == wall;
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

TEST_CASE("the learning report holds the counts, the plots and the map's coverage",
          "[tracking][learn][report]") {
  const RenderedGrid g = renderGrid(7, 0.7, 1.3, 0.7, 1.3, 0.0, 0.0, 4);
  const TrainingSet set = trainingSetOf(g);
  const LearnResult res =
      learnMap(set, groupByHeading(set.images), cameraInfo(g.world.explorer_camera), LearnParams{});
  REQUIRE(res.map.landmarkCount() >= 5);
  const std::string dir =
      (std::filesystem::temp_directory_path() / "tether_test_learning_report").string();
  std::filesystem::remove_all(dir);
  const ReportFiles files = writeLearningReport(
      res, set, dir, "test.tlm", {{"seed", 7}, {"params_yaml", "max_templates: 3\n"}});
  REQUIRE(std::filesystem::exists(files.json));
  std::ifstream in(files.json);
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["kept"].get<int>() == res.map.landmarkCount());
  CHECK(j["seed"] == 7);  // how the map was made
  CHECK(j["params_yaml"] == "max_templates: 3\n");
  // The coverage grid: inside the training area the map expects landmarks in view, and the
  // counts never exceed the map's.
  std::ifstream cov(std::filesystem::path(dir) / "coverage.dat");
  REQUIRE(cov.good());
  std::string line;
  int cells = 0, covered = 0;
  while (std::getline(cov, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double x, y;
    int n;
    ss >> x >> y >> n;
    ++cells;
    covered += n >= 5;
    CHECK(n <= res.map.landmarkCount());
  }
  CHECK(cells == 40 * 40);
  CHECK(covered > cells / 2);
  if (!gnuplotPngTerminal().empty()) {
    CHECK(std::filesystem::exists(std::filesystem::path(dir) / "coverage.png"));
    CHECK(std::filesystem::exists(std::filesystem::path(dir) / "cv_histogram.png"));
  } else {
    WARN("gnuplot missing: the report's plots are not checked");
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("the learning report warns where no landmark sees the training images",
          "[tracking][learn][report]") {
  // A 5 x 5 grid looking east, and 4 blank images (a wall too near to show texture) east of it.
  const RenderedGrid g = renderGrid(5, 0.7, 1.3, 0.7, 1.3, 0.0, 0.0, 4);
  TrainingSet set = trainingSetOf(g);
  const LearnParams params;
  const auto camera = cameraInfo(g.world.explorer_camera);
  const LearnResult clean = learnMap(set, groupByHeading(set.images), camera, params);
  REQUIRE(clean.stats.size() == 1);
  CHECK(clean.stats[0].unseen_images.empty());
  CHECK(blindSpotWarnings(clean, set).empty());
  for (int k = 0; k < 4; ++k) {
    TrainingImage ti;
    ti.image = cv::Mat(g.images.front().size(), CV_8UC1, cv::Scalar(180));
    ti.pose = Pose2(1.45 + 0.05 * (k % 2), 0.9 + 0.2 * (k / 2), 0.0);
    ti.heading_id = 0;
    set.images.push_back(ti);
  }
  const LearnResult res = learnMap(set, groupByHeading(set.images), camera, params);
  REQUIRE(res.stats.size() == 1);
  const auto& unseen = res.stats[0].unseen_images;
  REQUIRE(unseen.size() == 4);
  for (int i : unseen) CHECK(i >= 25);  // the blank ones, by training-set index
  const auto warnings = blindSpotWarnings(res, set);
  REQUIRE(warnings.size() == 1);
  INFO(warnings[0]);
  CHECK(warnings[0].find("4 of 29 training images see no tracked landmark") != std::string::npos);
  CHECK(warnings[0].find("looking 0 deg") != std::string::npos);
  CHECK(warnings[0].find("x 1.45 to 1.50 m, y 0.90 to 1.10 m") != std::string::npos);
}
