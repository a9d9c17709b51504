// What message validation refuses that decoding lets through: the absurd values a hostile host
// publishes (tether-flood), one case per check.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "common/message_validation.h"
#include "common/status_message.h"

using tether::common::validate;

namespace {
constexpr int64_t kFuture = int64_t{1} << 62;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

tether::odometry_t odometry() {
  tether::odometry_t m{};
  m.utime = 2000000;
  m.pose = {1.0, 2.0, 0.5};
  return m;
}
tether::tracker_t tracker() {
  tether::tracker_t m{};
  m.utime = 2000000;
  m.valid = true;
  m.rho = 2.0;
  m.explorer_pose = {1.0, 1.0, 0.0};
  return m;
}
}  // namespace

TEST_CASE("a negative message time or one beyond 2^53 us is invalid", "[lcm][validation]") {
  tether::odometry_t m = odometry();
  CHECK_FALSE(validate(m));
  m.utime = tether::common::kMaxUtime;
  CHECK_FALSE(validate(m));
  m.utime = 0;  // a sender without a clock yet
  CHECK_FALSE(validate(m));
  for (int64_t t : {int64_t{-1}, kFuture, tether::common::kMaxUtime + 1}) {
    m.utime = t;
    INFO(t);
    REQUIRE(validate(m));
    CHECK_THAT(*validate(m), Catch::Contains("time"));
  }
  // A forged heartbeat from 2^62 us once put 4.6e12 s on the launcher's progress line.
  tether::status_t s = tether::common::makeStatus(kFuture, "explorer", "mapping", "", 1, 2, {});
  CHECK(validate(s));
  s.utime = 5;
  CHECK_FALSE(validate(s));
}

TEST_CASE("a finite number beyond a billion (1e308) is invalid where NaN is", "[lcm][validation]") {
  tether::odometry_t o = odometry();
  o.pose.x = 1e308;
  CHECK(validate(o));
  tether::tracker_t t = tracker();
  t.explorer_cov[4] = -1e308;
  CHECK(validate(t));
  tether::pose_estimate_t p{};
  p.utime = 3;
  CHECK_FALSE(validate(p));
  p.cov[0] = 1e308;
  CHECK(validate(p));
  tether::image_t im{};
  im.utime = 3;
  im.width = im.height = 1;
  im.size = 1;
  im.data = {0};
  im.fx = 500.0;
  CHECK_FALSE(validate(im));
  im.fx = 1e308;
  CHECK(validate(im));
  im.fx = 500.0;
  im.encoding = 9;
  CHECK(validate(im));
}

TEST_CASE("a camera request names a camera, and a tracker's reason is short", "[lcm][validation]") {
  tether::camera_request_t c{};
  c.utime = 3;
  c.camera = "base";
  CHECK_FALSE(validate(c));
  c.camera = std::string(10 << 20, 'x');
  CHECK(validate(c));
  tether::tracker_t t = tracker();
  t.valid = false;
  t.reason = std::string(10 << 20, 'x');
  CHECK(validate(t));
  t.reason = "no_target";
  CHECK_FALSE(validate(t));
  t.num_used = 5;  // beams that are not there, valid or not
  CHECK(validate(t));
}

TEST_CASE("truth, captures and plans are validated before a report uses them",
          "[lcm][validation]") {
  tether::truth_t tr{};
  tr.utime = 3;
  tr.num_robots = 1;
  tr.names = {"explorer"};
  tr.poses = {{1.0, 2.0, 0.0}};
  CHECK_FALSE(validate(tr));
  tr.poses[0].y = kNaN;
  CHECK(validate(tr));
  tr.poses[0].y = 2.0;
  tr.names[0] = std::string(100, 'n');
  CHECK(validate(tr));

  tether::capture_t cap{};
  cap.utime = 3;
  cap.image.utime = 3;
  cap.image.width = cap.image.height = 1;
  cap.image.size = 1;
  cap.image.data = {0};
  CHECK_FALSE(validate(cap));
  cap.fused_pose.theta = std::numeric_limits<double>::infinity();
  CHECK(validate(cap));
  cap.fused_pose.theta = 0.0;
  cap.image.utime = -5;
  CHECK(validate(cap));

  tether::plan_t plan{};
  plan.utime = 3;
  plan.spacing = 0.5;
  plan.num_waypoints = 1;
  plan.waypoints.resize(1);
  plan.waypoints[0].num_headings = 1;
  plan.waypoints[0].headings = {0.0};
  CHECK_FALSE(validate(plan));
  plan.waypoints_done = 2;  // more done than planned
  CHECK(validate(plan));
  plan.waypoints_done = 1;
  plan.spacing = kNaN;
  CHECK(validate(plan));
}

TEST_CASE("a floor map and a relocation message are validated as their readers read them",
          "[lcm][validation]") {
  tether::occupancy_grid_t g{};
  g.utime = 3;
  g.resolution = 0.1;
  g.width = g.height = 2;
  g.num_cells = 4;
  g.cells = {0, 0, 100, -1};
  CHECK_FALSE(validate(g));
  g.resolution = 1e308;
  CHECK(validate(g));
  g.resolution = 0.1;
  g.width = 3;  // 4 cells for 3 x 2
  CHECK(validate(g));

  tether::relocation_t r{};
  r.utime = 3;
  r.sender = tether::relocation_t::EXPLORER;
  r.state = tether::relocation_t::LEG_DONE;
  CHECK_FALSE(validate(r));
  r.sender = 7;
  CHECK(validate(r));
  r.sender = tether::relocation_t::EXPLORER;
  r.station_pose.x = kNaN;
  CHECK(validate(r));
  r.station_pose.x = 0.0;
  r.num_area = 3;  // no corners follow
  CHECK(validate(r));
  r.num_area = 0;
  r.sender = tether::relocation_t::BASE;
  r.state = 99;
  CHECK(validate(r));
}
