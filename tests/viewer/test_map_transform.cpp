#include <catch2/catch.hpp>
#include <stdexcept>

#include "viewer/map_transform.h"

using tether::viewer::MapTransform;
using tether::viewer::MetricBounds;

namespace {
MetricBounds box(double x0, double y0, double x1, double y1) {
  MetricBounds b;
  b.extend({x0, y0});
  b.extend({x1, y1});
  return b;
}
}  // namespace

TEST_CASE("map transform fits bounds centred with y up", "[viewer][transform]") {
  // 10 m x 8 m into 860 x 724: 86 px/m limited by the width, 18 px above and below.
  const MapTransform t = MapTransform::fit(box(0, 0, 10, 8), 860, 724);
  CHECK(t.scale() == Approx(86.0));
  CHECK(t.offsetU() == Approx(0.0));
  CHECK(t.offsetV() == Approx(18.0));
  const cv::Point2d top_left = t.toPixel(0.0, 8.0);
  CHECK(top_left.x == Approx(0.0));
  CHECK(top_left.y == Approx(18.0));
  const cv::Point2d p = t.toPixel(2.0, 4.0);
  CHECK(p.x == Approx(172.0));
  CHECK(p.y == Approx(18.0 + 4.0 * 86.0));
  // Up in the world is up in the image.
  CHECK(t.toPixel(2.0, 5.0).y < p.y);
  CHECK(t.toPixel(3.0, 4.0).x > p.x);
  const Eigen::Vector2d back = t.toWorld(t.toPixel(3.3, -1.7));
  CHECK(back.x() == Approx(3.3));
  CHECK(back.y() == Approx(-1.7));
  CHECK(t.toPoint(2.0, 4.0) == cv::Point(172, 362));
}

TEST_CASE("map transform limited by height centres horizontally", "[viewer][transform]") {
  const MapTransform t = MapTransform::fit(box(-1, -1, 1, 3), 400, 200);
  CHECK(t.scale() == Approx(50.0));
  CHECK(t.offsetU() == Approx(150.0));
  CHECK(t.toPixel(0.0, 1.0).x == Approx(200.0));
  CHECK(t.toPixel(0.0, 1.0).y == Approx(100.0));
  const MetricBounds v = t.visible();
  CHECK(v.min.x() == Approx(-4.0));
  CHECK(v.max.x() == Approx(4.0));
  CHECK(v.min.y() == Approx(-1.0));
  CHECK(v.max.y() == Approx(3.0));
}

TEST_CASE("map transform rejects empty bounds and canvases", "[viewer][transform]") {
  CHECK_THROWS_AS(MapTransform::fit(MetricBounds{}, 100, 100), std::invalid_argument);
  CHECK_THROWS_AS(MapTransform::fit(box(1, 1, 1, 2), 100, 100), std::invalid_argument);
  CHECK_THROWS_AS(MapTransform::fit(box(0, 0, 1, 1), 0, 100), std::invalid_argument);
  CHECK_THROWS_AS(MapTransform::fromParameters(0.0, 0, 0, 0, 0, 10, 10), std::invalid_argument);
}

TEST_CASE("far and non-finite points stay drawable", "[viewer][transform]") {
  const MapTransform t = MapTransform::fit(box(0, 0, 1, 1), 100, 100);
  const cv::Point far = t.toPoint(1e12, -1e12);
  CHECK(far.x == 1000000);
  CHECK(far.y == 1000000);
  const cv::Point nan = t.toPoint(std::nan(""), 0.0);
  CHECK(nan.x == -1000000);
}

TEST_CASE("metric bounds pad to a minimum size and ignore non-finite points",
          "[viewer][transform]") {
  MetricBounds b;
  b.extend({1.0, 1.0});
  b.extend({std::nan(""), 5.0});
  CHECK_FALSE(b.empty);
  CHECK(b.max.y() == Approx(1.0));
  const MetricBounds p = b.padded(0.5, 3.0);
  CHECK(p.min.x() == Approx(-0.5));
  CHECK(p.max.x() == Approx(2.5));
  b.extend({5.0, 2.0});
  const MetricBounds q = b.padded(0.5, 3.0);
  CHECK(q.min.x() == Approx(0.5));
  CHECK(q.max.x() == Approx(5.5));
  CHECK(q.max.y() - q.min.y() == Approx(3.0));
  CHECK(q.contains({3.0, 1.5}));
  CHECK_FALSE(q.contains({6.0, 1.5}));
}
