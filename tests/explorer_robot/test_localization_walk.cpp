// The single-robot localization walk (explorer_robot/localization_walk.h) without LCM: a
// unicycle whose odometry over-reads distance and rotation, an image answered at once, and a
// visual fix from the truth (or a bad one, or none) a little later.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <sstream>

#include "common/angle.h"
#include "explorer_robot/localization_walk.h"
#include "fusion/visual_fix_noise.h"

using namespace tether::explorer_robot;
using tether::common::kPi;
using tether::common::Pose2;
using tether::common::PoseWithCovariance;

namespace {

// A square-ish route in a 2 m room (heading = direction of the move, as randomWalk gives).
std::vector<Pose2> route(int steps) {
  std::vector<Pose2> g;
  Pose2 p(0.5, 0.5, 0.0);
  const double turns[] = {0.0, 1.2, 0.9, -0.6, 1.4, 0.8, -1.0, 1.1};
  for (int k = 0; k < steps; ++k) {
    const double h = tether::common::wrapAngle(p.theta + turns[k % 8]);
    const Eigen::Vector2d to = p.translation() + 0.5 * Eigen::Vector2d(std::cos(h), std::sin(h));
    p = Pose2(std::clamp(to.x(), 0.3, 1.7), std::clamp(to.y(), 0.3, 1.7), h);
    g.push_back(p);
  }
  return g;
}

PoseWithCovariance startAt(const Pose2& p) {
  return {p, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()};
}

struct Harness {
  LocalizationWalk walk;
  Pose2 truth, odom;
  int64_t t = 1'000'000;
  double dist_scale = 1.03, turn_scale = 1.08;  // odometry over-reads: drift grows
  double fix_delay_s = 0.2;
  // Makes the fix for an image taken at the truth pose; nothing: no fix is sent.
  std::function<std::optional<std::pair<PoseWithCovariance, bool>>(const Pose2&)> fixer;
  std::optional<int64_t> image_at;
  Pose2 image_truth;
  bool answer_images = true;
  std::vector<WalkStopRecord> stops;
  std::vector<Pose2> truth_at_stop;
  std::vector<int64_t> requests;
  std::vector<double> request_views;  // walk.viewHeading() when each image was asked for
  std::vector<Pose2> request_truth;   // the truth then
  int image_view = 0;                 // which view of its stop the last image was (1: the first)
  int64_t extra_at_stop_start = 0;

  Harness(std::vector<Pose2> goals, LocalizationWalkParams p = {},
          std::vector<double> views = {0.0, kPi / 2, kPi, -kPi / 2})
      : walk(std::move(goals), std::move(views), startAt({0.5, 0.5, 0.0}), p),
        truth(0.5, 0.5, 0.0),
        odom(0.0, 0.0, 0.0) {
    fixer = [](const Pose2& at) {
      return std::make_optional(std::make_pair(
          PoseWithCovariance{at, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()}, true));
    };
  }

  void run(double seconds) {
    const double dt = 0.02;
    walk.addOdometry(t, odom);
    for (int i = 0; i < static_cast<int>(seconds / dt) && !walk.done(); ++i) {
      const WalkOutputs out = walk.step(t);
      if (out.request_image) {
        requests.push_back(*out.request_image);
        request_views.push_back(walk.viewHeading());
        request_truth.push_back(truth);
        image_view = static_cast<int>(walk.counters().extra_views - extra_at_stop_start) + 1;
        if (answer_images) {
          walk.imageArrived(*out.request_image, t);
          image_at = t;
          image_truth = truth;
        }
      }
      if (out.stop) {
        extra_at_stop_start = walk.counters().extra_views;
        stops.push_back(*out.stop);
        truth_at_stop.push_back(truth);
      }
      if (image_at && t - *image_at >= static_cast<int64_t>(fix_delay_s * 1e6)) {
        if (const auto f = fixer(image_truth)) walk.visualFix(*image_at, f->first, f->second);
        image_at.reset();
      }
      const Pose2 step{out.cmd.v * dt, 0.0, out.cmd.omega * dt};
      truth = truth.compose(step);
      odom = odom.compose({step.x * dist_scale, 0.0, step.theta * turn_scale});
      t += static_cast<int64_t>(dt * 1e6);
      walk.addOdometry(t, odom);
    }
  }
};

double err(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

TEST_CASE("visual fixes keep the walk's estimate on the truth while odometry drifts",
          "[localization_walk]") {
  Harness h(route(8));
  h.run(600.0);
  REQUIRE(h.walk.done());
  REQUIRE(h.stops.size() == 8);
  CHECK(h.walk.counters().fixes_used == 8);
  CHECK(h.walk.stepsDone() == 8);
  double max_fused = 0.0;
  for (std::size_t k = 0; k < h.stops.size(); ++k) {
    const auto& s = h.stops[k];
    INFO("stop " << s.step);
    CHECK(s.outcome == FixOutcome::kUsed);
    CHECK(s.step == static_cast<int>(k) + 1);
    CHECK(s.reached);
    CHECK(s.mahalanobis2 >= 0.0);
    REQUIRE(s.fix);
    max_fused = std::max(max_fused, err(s.fused, h.truth_at_stop[k]));
    // The robot looked along the map's viewing direction nearest its step's heading.
    // (Within the heading error the odometry gathered since the last fix.)
    CHECK(std::abs(tether::common::angleDiff(h.truth_at_stop[k].theta, s.view_heading)) < 0.15);
    CHECK(std::fmod(std::abs(s.view_heading) + 1e-9, kPi / 2) < 1e-6);
    CHECK(std::abs(tether::common::angleDiff(s.view_heading, s.goal.theta)) <= kPi / 4 + 1e-9);
  }
  const double odo_end = err(h.stops.back().odometry, h.truth_at_stop.back());
  INFO("largest fused error " << max_fused << " m, odometry at the end " << odo_end << " m");
  // Each fix (exact, but weighted as 3 cm by the noise floor) pulls the estimate most of the
  // way back; measured 3.6 cm and 17 cm.
  CHECK(max_fused < 0.05);
  CHECK(odo_end > 0.12);
  CHECK(err(h.stops.back().fused, h.truth_at_stop.back()) < odo_end / 4);
}

TEST_CASE("without usable fixes the walk's estimate is odometry alone", "[localization_walk]") {
  Harness h(route(6));
  h.fixer = [](const Pose2& at) {
    return std::make_optional(
        std::make_pair(PoseWithCovariance{at, Eigen::Matrix3d::Identity() * 1e-4}, false));
  };
  h.run(600.0);
  REQUIRE(h.walk.done());
  REQUIRE(h.stops.size() == 6);
  CHECK(h.walk.counters().fixes_rejected_by_localizer == 6);
  CHECK(h.walk.counters().extra_views == 0);
  CHECK(h.walk.counters().fixes_used == 0);
  for (const auto& s : h.stops) {
    CHECK(s.outcome == FixOutcome::kRejectedByLocalizer);
    CHECK(s.views == 1);
    CHECK(err(s.fused, s.odometry) < 1e-9);
  }
  CHECK(err(h.stops.back().fused, h.truth_at_stop.back()) > 0.1);

  // Looking again: every stop tries all four directions before giving up.
  LocalizationWalkParams p;
  p.max_views = 4;
  Harness h4(route(6), p);
  h4.fixer = h.fixer;
  h4.run(900.0);
  REQUIRE(h4.stops.size() == 6);
  CHECK(h4.walk.counters().fixes_rejected_by_localizer == 24);
  CHECK(h4.walk.counters().extra_views == 18);
  for (const auto& s : h4.stops) CHECK(s.views == 4);
}

TEST_CASE("a rejected view makes the robot look in another direction", "[localization_walk]") {
  // The localizer rejects every view along the step's nearest direction and accepts others.
  auto rejectFirst = [](Harness& h) {
    h.fixer = [&h](const Pose2& at) {
      const bool first = h.image_view == 1;
      return std::make_optional(std::make_pair(
          PoseWithCovariance{at, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()}, !first));
    };
  };
  LocalizationWalkParams four;
  four.max_views = 4;
  Harness h(route(5), four);
  rejectFirst(h);
  h.run(900.0);
  REQUIRE(h.walk.done());
  REQUIRE(h.stops.size() == 5);
  CHECK(h.walk.counters().fixes_used == 5);
  CHECK(h.walk.counters().fixes_rejected_by_localizer == 5);
  CHECK(h.walk.counters().extra_views == 5);
  for (std::size_t k = 0; k < h.stops.size(); ++k) {
    const auto& s = h.stops[k];
    INFO("stop " << s.step);
    CHECK(s.outcome == FixOutcome::kUsed);
    CHECK(s.views == 2);
    // The second view is a quarter turn from the first (the least turn), and the robot
    // really faced it when the image was taken.
    const double first = nearestViewHeading({0.0, kPi / 2, kPi, -kPi / 2}, s.goal.theta);
    CHECK(std::abs(std::abs(tether::common::angleDiff(s.view_heading, first)) - kPi / 2) < 1e-9);
    CHECK(std::abs(tether::common::angleDiff(h.truth_at_stop[k].theta, s.view_heading)) < 0.15);
    // One exact fix per stop, weighted as 3 cm, after a prior the extra turn made worse
    // (the odometry over-reads turns by 8 %): measured up to 5.9 cm.
    CHECK(err(s.fused, h.truth_at_stop[k]) < 0.08);
  }
  CHECK(err(h.stops.back().fused, h.truth_at_stop.back()) <
        err(h.stops.back().odometry, h.truth_at_stop.back()) / 2);

  // One view per stop (the default): the rejected view ends the stop.
  Harness h1(route(5));
  rejectFirst(h1);
  h1.run(900.0);
  REQUIRE(h1.stops.size() == 5);
  CHECK(h1.walk.counters().fixes_used == 0);
  CHECK(h1.walk.counters().extra_views == 0);
  for (const auto& s : h1.stops) {
    CHECK(s.outcome == FixOutcome::kRejectedByLocalizer);
    CHECK(s.views == 1);
  }
}

TEST_CASE("the view heading is where the robot faces when it asks for an image",
          "[localization_walk]") {
  LocalizationWalkParams four;
  four.max_views = 4;
  Harness h(route(4), four);
  // The first view of each stop is rejected: the second is asked for in another direction.
  h.fixer = [&h](const Pose2& at) {
    return std::make_optional(std::make_pair(
        PoseWithCovariance{at, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()}, h.image_view > 1));
  };
  h.run(900.0);
  REQUIRE(h.stops.size() == 4);
  REQUIRE(h.request_views.size() == 8);
  for (std::size_t k = 0; k < h.stops.size(); ++k) {
    const auto& s = h.stops[k];
    INFO("stop " << s.step);
    const double first = h.request_views[2 * k], second = h.request_views[2 * k + 1];
    const double nearest = nearestViewHeading({0.0, kPi / 2, kPi, -kPi / 2}, s.goal.theta);
    CHECK(std::abs(tether::common::angleDiff(first, nearest)) < 1e-9);
    CHECK(std::abs(std::abs(tether::common::angleDiff(second, first)) - kPi / 2) < 1e-9);
    // The record keeps the last view's heading; the robot faced each one when asked (within
    // the heading error its odometry gathered since the last fix).
    CHECK(std::abs(tether::common::angleDiff(second, s.view_heading)) < 1e-12);
    for (std::size_t v : {2 * k, 2 * k + 1})
      CHECK(std::abs(tether::common::angleDiff(h.request_truth[v].theta, h.request_views[v])) <
            0.15);
  }
}

TEST_CASE("a wild fix is gated and leaves the estimate alone", "[localization_walk]") {
  Harness h(route(3));
  int n = 0;
  h.fixer = [&n](const Pose2& at) {
    Pose2 p = at;
    if (++n == 2) p.x += 1.0;  // the second fix is 1 m off
    return std::make_optional(
        std::make_pair(PoseWithCovariance{p, Eigen::Matrix3d::Identity() * 1e-4}, true));
  };
  h.run(600.0);
  REQUIRE(h.stops.size() == 3);
  CHECK(h.stops[1].outcome == FixOutcome::kGated);
  CHECK(h.stops[1].mahalanobis2 > 100.0);
  CHECK(err(h.stops[1].fused, h.truth_at_stop[1]) < 0.05);
  CHECK(h.walk.counters().fixes_gated == 1);
  CHECK(h.walk.counters().fixes_used == 2);
}

TEST_CASE("an estimate a wrong fix misled is pulled back by the fixes it gated",
          "[localization_walk]") {
  // The filter is sure of a start 30 cm from where the robot stands (as after a wrong fix that
  // got in); every fix afterwards is right. One fix per stop: after two gated fixes in a row the
  // filter takes itself to be lost and widens its covariance.
  auto run = [](int lost_after) {
    LocalizationWalkParams p;
    p.ekf.lost_after_rejections = lost_after;
    Harness h(route(7), p);
    h.truth = Pose2(0.8, 0.5, 0.0);
    h.run(900.0);
    REQUIRE(h.stops.size() == 7);
    return std::make_pair(err(h.stops.back().fused, h.truth_at_stop.back()),
                          h.walk.ekf().recoveries());
  };
  const auto [recovered, recoveries] = run(LocalizationWalkParams{}.ekf.lost_after_rejections);
  INFO("final fused error " << recovered << " m after " << recoveries << " recoveries");
  CHECK(recoveries >= 1);
  CHECK(recovered < 0.05);
  // The filter's generic setting (8 rejections, for 10 Hz tracker fixes) stays lost over the
  // 7 stops.
  const auto [lost, none] = run(8);
  CHECK(none == 0);
  CHECK(lost > 0.2);
}

TEST_CASE("a fix that never comes times out and the walk goes on", "[localization_walk]") {
  LocalizationWalkParams p;
  p.fix_timeout_s = 2.0;
  Harness h(route(3), p);
  h.fixer = [](const Pose2&) { return std::optional<std::pair<PoseWithCovariance, bool>>(); };
  h.run(600.0);
  REQUIRE(h.walk.done());
  REQUIRE(h.stops.size() == 3);
  CHECK(h.walk.counters().fixes_timed_out == 3);
  for (const auto& s : h.stops) {
    CHECK(s.outcome == FixOutcome::kTimedOut);
    CHECK(s.image_utime > 0);
    // Stopped for the whole timeout after the image.
    CHECK(s.utime - s.image_utime >= 2'000'000);
    CHECK(s.utime - s.image_utime < 2'200'000);
  }
}

TEST_CASE("a camera that does not answer is asked again, then the stop is skipped",
          "[localization_walk]") {
  LocalizationWalkParams p;
  p.capture_attempts = 3;
  p.capture_timeout_s = 1.0;
  Harness h(route(2), p);
  h.answer_images = false;
  h.run(600.0);
  REQUIRE(h.walk.done());
  CHECK(h.requests.size() == 6);
  CHECK(h.walk.counters().image_retries == 4);
  CHECK(h.walk.counters().stops_without_image == 2);
  for (const auto& s : h.stops) {
    CHECK(s.outcome == FixOutcome::kNoImage);
    CHECK(s.image_utime == -1);
    CHECK_FALSE(s.fix);
  }
  // Every request of a stop has a new id; a late answer to the first one still counts.
  for (std::size_t i = 1; i < h.requests.size(); ++i) CHECK(h.requests[i] > h.requests[i - 1]);
}

TEST_CASE("images and fixes nobody waits for are counted, not used", "[localization_walk]") {
  LocalizationWalk walk(route(1), {0.0}, startAt({0.5, 0.5, 0.0}));
  const PoseWithCovariance z{{0.5, 0.5, 0.0}, Eigen::Matrix3d::Identity() * 1e-4};
  CHECK_FALSE(walk.imageArrived(1, 10));
  CHECK_FALSE(walk.visualFix(10, z, true));
  CHECK(walk.counters().images_unmatched == 1);
  CHECK(walk.counters().fixes_unmatched == 1);
  CHECK(walk.state() == LocalizationWalk::State::kWaitingForOdometry);
  CHECK_FALSE(walk.ekf().initialized());
  // The first odometry starts the filter at the start pose, whatever the odometry frame.
  CHECK(walk.addOdometry(100, {3.0, -2.0, 1.0}));
  CHECK(walk.ekf().initialized());
  CHECK(err(walk.pose(), {0.5, 0.5, 0.0}) < 1e-12);
  CHECK_FALSE(walk.addOdometry(100, {3.0, -2.0, 1.0}));
}

TEST_CASE("bad walk parameters are refused", "[localization_walk]") {
  const auto start = startAt({0.5, 0.5, 0.0});
  LocalizationWalkParams p;
  p.fix_timeout_s = p.ekf.buffer_horizon_s;
  CHECK_THROWS_WITH(LocalizationWalk(route(1), {}, start, p),
                    Catch::Contains("fix_timeout_s") && Catch::Contains("buffer_horizon_s"));
  p = {};
  p.capture_attempts = 0;
  CHECK_THROWS_AS(LocalizationWalk(route(1), {}, start, p), std::invalid_argument);
  PoseWithCovariance bad = start;
  bad.cov(2, 2) = -1.0;
  CHECK_THROWS_WITH(LocalizationWalk(route(1), {}, bad), Catch::Contains("positive definite"));
  CHECK_THROWS_AS(LocalizationWalk({Pose2(NAN, 0, 0)}, {}, start), std::invalid_argument);
}

TEST_CASE("a walk stop is one CSV line with the header's columns", "[localization_walk]") {
  auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  WalkStopRecord r;
  r.step = 3;
  r.outcome = FixOutcome::kTimedOut;
  const std::string no_fix = walkStopCsvLine(r);
  CHECK(columns(no_fix) == columns(walkStopCsvHeader()));
  CHECK(no_fix.find('\n') == std::string::npos);
  CHECK(no_fix.rfind(",timed_out,0") == no_fix.size() - 12);
  r.fix = PoseWithCovariance{{1.25, 0.5, 0.1}, Eigen::Matrix3d::Identity()};
  r.fix_accepted = true;
  r.mahalanobis2 = 2.5;
  r.outcome = FixOutcome::kUsed;
  const std::string with_fix = walkStopCsvLine(r);
  CHECK(columns(with_fix) == columns(walkStopCsvHeader()));
  r.views = 3;
  const std::string three_views = walkStopCsvLine(r);
  CHECK(three_views.find(",1.25,0.5,0.1,1,2.5,used,3") != std::string::npos);
}

TEST_CASE("a visual fix gets the model-error floor on its covariance", "[localization_walk]") {
  Eigen::Matrix3d c;
  c << 1e-4, 2e-5, 0, 0, 4e-4, 0, 0, 0, 1e-5;  // not symmetric: made so
  const auto z = tether::fusion::visualFixObservation({1, 2, 0.5}, c);
  CHECK(z.pose.x == 1.0);
  CHECK(z.cov(0, 0) == Approx(1e-4 + 0.03 * 0.03));
  CHECK(z.cov(1, 1) == Approx(4e-4 + 0.03 * 0.03));
  CHECK(z.cov(2, 2) == Approx(1e-5 + std::pow(tether::common::deg2rad(1.0), 2)));
  CHECK(z.cov(0, 1) == Approx(1e-5));
  CHECK(z.cov(1, 0) == Approx(1e-5));
  tether::fusion::VisualFixNoise none{0.0, 0.0};
  CHECK(tether::fusion::visualFixObservation({1, 2, 0.5}, c, none).cov(0, 0) == Approx(1e-4));
  tether::fusion::VisualFixNoise bad{-0.01, 0.0};
  CHECK_THROWS_AS(tether::fusion::visualFixObservation({1, 2, 0.5}, c, bad), std::invalid_argument);
}

TEST_CASE("a view chooser decides where the robot looks at each stop", "[localization_walk]") {
  Harness h(route(4));
  // Always the view behind the robot's estimate, as a map with a blank wall ahead would say.
  std::vector<Pose2> asked_at;
  h.walk.setViewChooser([&](const Pose2& estimate, const std::vector<double>& views, double goal) {
    CHECK(views.size() == 4);
    asked_at.push_back(estimate);
    return nearestViewHeading(views, goal + kPi);
  });
  h.run(400.0);
  REQUIRE(h.walk.done());
  REQUIRE(h.stops.size() == 4);
  REQUIRE(asked_at.size() == 4);
  for (std::size_t k = 0; k < h.stops.size(); ++k) {
    const auto& s = h.stops[k];
    INFO("stop " << s.step);
    CHECK(std::abs(tether::common::angleDiff(
              s.view_heading,
              nearestViewHeading({0.0, kPi / 2, kPi, -kPi / 2}, s.goal.theta + kPi))) < 1e-9);
    // Asked at the end of the step, from the estimate there, and the robot turned that way
    // (the step's turn and the half turn, up to 1.4 pi, on odometry that over-reads rotation by
    // 8 % end up to 0.35 rad short).
    CHECK(err(asked_at[k], s.goal) < 0.1);
    CHECK(std::abs(tether::common::angleDiff(h.truth_at_stop[k].theta, s.view_heading)) < 0.45);
    CHECK(std::abs(tether::common::angleDiff(h.truth_at_stop[k].theta, s.goal.theta)) > 1.0);
  }
}

TEST_CASE("the nearest view heading is the goal's own without views", "[localization_walk]") {
  CHECK(nearestViewHeading({}, 0.7) == Approx(0.7));
  CHECK(nearestViewHeading({0.0, kPi / 2}, 1.0) == Approx(kPi / 2));
  CHECK(nearestViewHeading({0.0, kPi / 2}, -0.2) == Approx(0.0));
}
