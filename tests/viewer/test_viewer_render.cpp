// The viewer library fed with encoded messages (no bus): frame timing, pixels, panels.
#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "common/image_codec.h"
#include "session_log_fixture.h"
#include "sim/top_down_map.h"
#include "sim/world.h"
#include "viewer/camera_panel.h"
#include "viewer/draw_style.h"
#include "viewer/viewer.h"

using namespace tether::viewer;
using namespace tether::viewer::testing;

namespace {

ViewerOptions fixedOptions(double fps = 10.0) {
  ViewerOptions o;
  o.fps = fps;
  o.map.bounds = testBounds();
  return o;
}

struct Recorded {
  std::vector<cv::Mat> frames;
  std::vector<int64_t> stamps;
};

Viewer::FrameCallback recordInto(Recorded& r) {
  return [&r](const cv::Mat& frame, int64_t stamp, int64_t) {
    r.frames.push_back(frame.clone());
    r.stamps.push_back(stamp);
  };
}

int countColor(const cv::Mat& img, const cv::Scalar& c, int tol) {
  int n = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      if (std::abs(v[0] - c[0]) <= tol && std::abs(v[1] - c[1]) <= tol &&
          std::abs(v[2] - c[2]) <= tol)
        ++n;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("the viewer draws a session's end state where the poses map", "[viewer][render]") {
  Recorded rec;
  Viewer viewer(fixedOptions(), nullptr, recordInto(rec));
  for (const auto& e : sessionEvents()) {
    CHECK(viewer.onEncoded(e.channel, e.data.data(), static_cast<int>(e.data.size())) ==
          Viewer::Outcome::kApplied);
  }
  viewer.finish();
  REQUIRE(rec.frames.size() == static_cast<size_t>(expectedFrames(10)));
  CHECK(rec.stamps.front() == kT0);
  CHECK(rec.stamps.back() == kT0 + kSteps * kStep);
  CHECK(rec.frames.back().size() == viewer.frameSize());
  CHECK(viewer.frameSize() == cv::Size(860 + 340, 760));

  const MapTransform expected =
      MapTransform::fit(testBounds(), 860, 760 - MapRenderer::kLegendHeight);
  CHECK(viewer.map().transform().scale() == Approx(expected.scale()));
  checkSessionFrame(rec.frames.back(), expected);

  // Ground truth is in the legend only when TRUTH arrived.
  const cv::Mat legend = rec.frames.back()(
      cv::Rect(0, 760 - MapRenderer::kLegendHeight, 860, MapRenderer::kLegendHeight));
  CHECK(countColor(legend, style::kTruth, 10) > 5);

  // The first frame shows the start: the explorer where it was at t0.
  const cv::Point start = expected.toPoint(explorerFused(0.0).translation());
  CHECK(exactColor(rec.frames.front(), start, style::kExplorer));
  CHECK_FALSE(exactColor(rec.frames.front(), expected.toPoint(explorerFused(1.0).translation()),
                         style::kExplorer));

  // The explorer camera box shows the capture's image (grey 90) in place of a camera image.
  const cv::Rect cam = cameraImageRect(viewer.explorerCameraArea(), {32, 24});
  const cv::Vec3b px =
      rec.frames.back().at<cv::Vec3b>(cam.y + cam.height / 2, cam.x + cam.width / 2);
  CHECK(px == cv::Vec3b(90, 90, 90));
}

TEST_CASE("the status panel reports tracker, filter, plan and bad messages", "[viewer][render]") {
  Viewer viewer(fixedOptions(), nullptr, nullptr);
  for (const auto& e : sessionEvents())
    viewer.onEncoded(e.channel, e.data.data(), static_cast<int>(e.data.size()));
  tether::status_t st{};
  st.utime = kT0 + 10;
  st.process = "base";
  st.state = "tracking";
  st.done = 3;
  st.total = 9;
  st.counter_names = {"rejected_fits"};
  st.counter_values = {4};
  st.num_counters = 1;
  CHECK(viewer.onMessage(Channel::kStatus, st) == Viewer::Outcome::kApplied);
  const std::vector<uint8_t> garbage(40, 0x5a);
  CHECK(viewer.onEncoded("TRACKER", garbage.data(), static_cast<int>(garbage.size())) ==
        Viewer::Outcome::kUndecodable);
  CHECK(viewer.onEncoded("EXPLORER_CMD", garbage.data(), 40) == Viewer::Outcome::kIgnored);

  std::string all;
  for (const auto& line : statusLines(viewer.state(), viewer.facts())) all += line.text + "\n";
  CAPTURE(all);
  CHECK(all.find("t = 2.00 s") != std::string::npos);
  CHECK(all.find("tracker: LASER, tracking") != std::string::npos);
  CHECK(all.find("21 valid, 0 not") != std::string::npos);
  CHECK(all.find("7 accepted, 3 rejected; odometry+tracker") != std::string::npos);
  CHECK(all.find("plan: 2/4 waypoints done, leg 1") != std::string::npos);
  CHECK(all.find("1 captures") != std::string::npos);
  CHECK(all.find("base: tracking 3/9") != std::string::npos);
  CHECK(all.find("rejected_fits=4") != std::string::npos);
  CHECK(all.find("undecodable/invalid messages: 1") != std::string::npos);
  CHECK(all.find("last: TRACKER: message could not be decoded") != std::string::npos);
  CHECK(viewer.state().ignoredCount() == 1);

  tether::tracker_t lost{};
  lost.utime = kT0 + 20;
  lost.method = tether::tracker_t::HELIX;
  lost.reason = "no_target";
  viewer.onMessage(Channel::kTracker, lost);
  const auto lines = statusLines(viewer.state(), viewer.facts());
  bool warned = false;
  for (const auto& l : lines)
    warned |= l.warning && l.text == "tracker: HELIX, NOT VALID: no_target";
  CHECK(warned);
}

TEST_CASE("the helix detection is drawn on the base image at its bearing", "[viewer][render]") {
  Viewer viewer(fixedOptions(), nullptr, nullptr);
  tether::common::CameraIntrinsics k;
  k.fx = k.fy = 0.5 * 640 / std::tan(0.5 * 1.0471975511965976);
  k.cx = 319.5;
  k.cy = 239.5;
  const double pan = 0.3, phi = 0.5;
  const auto img = tether::common::encodeImage(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)),
                                               tether::image_t::PNG, kT0, k, pan);
  REQUIRE(viewer.onMessage(Channel::kBaseCamera, img) == Viewer::Outcome::kApplied);
  tether::tracker_t tr = makeTracker(kT0, 1.0);
  tr.method = tether::tracker_t::HELIX;
  tr.phi = phi;
  tr.used_beams.clear();
  tr.num_used = 0;
  REQUIRE(viewer.onMessage(Channel::kTracker, tr) == Viewer::Outcome::kApplied);

  const cv::Mat frame = viewer.compose();
  const cv::Rect rect = cameraImageRect(viewer.baseCameraArea(), {640, 480});
  const double s = rect.width / 640.0;
  // Left of the image centre: the target is 0.2 rad to the left of the optical axis.
  const double u = k.cx - k.fx * std::tan(phi - pan);
  CHECK(u == Approx(319.5 - 554.256 * std::tan(0.2)).epsilon(1e-4));
  const int x = rect.x + static_cast<int>(std::lround((u + 0.5) * s - 0.5));
  const int y = rect.y + rect.height / 2;
  CHECK(nearColor(frame, {x, y}, style::kHelix, 1, 30));
  const int mirrored = rect.x + rect.width - 1 - (x - rect.x);
  CHECK_FALSE(nearColor(frame, {mirrored, y}, style::kHelix, 2, 60));
  const cv::Mat row = frame(cv::Rect(rect.x, y, rect.width, 1));
  const int helix_px = countColor(row, style::kHelix, 30);
  CHECK(helix_px >= 1);
  CHECK(helix_px <= 3);

  // With the laser method there is no helix line.
  tr.method = tether::tracker_t::LASER;
  tr.utime = kT0 + 1;
  viewer.onMessage(Channel::kTracker, tr);
  const cv::Mat frame2 = viewer.compose();
  CHECK(countColor(frame2(cv::Rect(rect.x, y, rect.width, 1)), style::kHelix, 30) == 0);

  // The bearing column: behind the camera or without intrinsics, nothing.
  CameraFrame cf;
  cf.fx = 100.0;
  cf.cx = 50.0;
  CHECK(bearingColumn(cf, 0.0).value() == Approx(50.0));
  CHECK(bearingColumn(cf, 0.3).value() < 50.0);
  CHECK_FALSE(bearingColumn(cf, 2.0).has_value());
  cf.fx = 0.0;
  CHECK_FALSE(bearingColumn(cf, 0.0).has_value());
}

TEST_CASE("with a world the walls come from sim's top-down map under the same transform",
          "[viewer][render]") {
  auto world = std::make_shared<const tether::sim::World>(tether::sim::loadWorld("tiny"));
  MapRenderer map(MapOptions{}, world);
  REQUIRE(map.hasTransform());
  const MapTransform& t = map.transform();
  const auto [lo, hi] = world->bounds();
  // sim::MapTransform shifted by whole pixels: the world corner lands on a pixel centre.
  const cv::Point2d corner = t.toPixel(lo.x(), hi.y());
  CHECK(corner.x == Approx(std::round(corner.x)));
  CHECK(corner.y == Approx(std::round(corner.y)));
  const tether::sim::MapTransform st =
      tether::sim::mapTransformFor(*world, t.scale(), MapRenderer::kWorldMargin);
  const Eigen::Vector2d probe(1.3, 0.7);
  CHECK(t.toPixel(probe).x - st.toPixel(probe).x() == Approx(corner.x - MapRenderer::kWorldMargin));
  CHECK(t.toPixel(probe).y - st.toPixel(probe).y() == Approx(corner.y - MapRenderer::kWorldMargin));

  ViewState empty;
  const cv::Mat img = map.render(empty);
  // A textured wall (dark grey) along y = 0, free floor in the middle, the box in its colour.
  const Eigen::Vector2d wall_mid = 0.5 * (world->walls[0].a + world->walls[0].b);
  CHECK(nearColor(img, t.toPoint(wall_mid), cv::Scalar(80, 80, 80), 1, 30));
  CHECK_FALSE(nearColor(img, t.toPoint(Eigen::Vector2d(1.0, 1.0)), cv::Scalar(80, 80, 80), 2, 30));
  CHECK(exactColor(img, t.toPoint(world->boxes[0].center), cv::Scalar(90, 130, 170)));
  // The fitted view keeps the whole world inside the canvas.
  CHECK(t.toPixel(lo.x(), lo.y()).y < 760 - MapRenderer::kLegendHeight);
  CHECK(t.toPixel(hi.x(), hi.y()).x < 860);
}

TEST_CASE("without world or bounds the view fits what was seen and grows", "[viewer][render]") {
  MapRenderer map(MapOptions{});
  CHECK_FALSE(map.hasTransform());
  ViewState s;
  REQUIRE(s.apply(makePlan(kT0)));
  map.render(s);
  REQUIRE(map.hasTransform());
  for (const auto& p : planWaypoints()) CHECK(map.transform().visible().contains({p.x, p.y}));
  const double scale0 = map.transform().scale();

  // The explorer drives far out: the view refits to keep it in.
  tether::truth_t far = makeTruth(kT0 + 1, 0.0);
  far.poses[1].x = 30.0;
  REQUIRE(s.apply(far));
  const cv::Mat img = map.render(s);
  CHECK(map.transform().visible().contains({30.0, 5.0}));
  CHECK(map.transform().scale() < scale0);
  CHECK(nearColor(
      img,
      map.transform().toPoint(30.0, 5.0) +
          cv::Point(-std::max(4, static_cast<int>(std::lround(0.2 * map.transform().scale()))), 0),
      style::kTruth, 1, 60));
}

TEST_CASE("deferred frames are drawn once per flush and extra ones dropped", "[viewer][render]") {
  Recorded rec;
  Viewer viewer(fixedOptions(), nullptr, recordInto(rec));
  viewer.setDeferred(true);
  const auto events = sessionEvents();
  // The whole session arrives in one burst: one frame at the flush, the rest dropped.
  for (const auto& e : events)
    viewer.onEncoded(e.channel, e.data.data(), static_cast<int>(e.data.size()));
  CHECK(rec.frames.empty());
  viewer.flush();
  REQUIRE(rec.frames.size() == 1);
  CHECK(viewer.facts().frames_dropped == expectedFrames(10) - 2);
  viewer.finish();
  CHECK(rec.frames.size() == 2);
  checkSessionFrame(rec.frames.back(), viewer.map().transform());
}
