// Scene variants: a changed scene differs from the mapped one where its changes are seen, and
// nowhere else.
#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "common/param_reader.h"
#include "sim/camera_renderer.h"
#include "sim/scene_variants.h"
#include "sim/world.h"

using tether::common::kPi;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

const char* kRoom = R"(
walls:
  - {a: [0, 0], b: [6, 0], height: 2.5, texture: fruits.jpg, texture_scale: 1.0}
  - {a: [6, 0], b: [6, 4], height: 2.5, intensity: 0.6,
     posters: [{at: 1.5, width: 0.8, bottom: 0.7, height: 0.6, texture: baboon.jpg}]}
  - {a: [6, 4], b: [0, 4], height: 2.5, texture: building.jpg, texture_scale: 1.2}
  - {a: [0, 4], b: [0, 0], height: 2.5, texture: board.jpg}
boxes:
  - {center: [4.5, 3.0], size: [0.6, 0.4], height: 0.7, texture: stuff.jpg}
rooms:
  - {name: r, polygon: [[0, 0], [6, 0], [6, 4], [0, 4]], base_station: [1, 1, 0]}
base: {start: [1, 1, 0]}
explorer: {start: [1, 3, 0]}
scenes:
  poster: {replace_posters: [{wall: 1, poster: 0, texture: messi5.jpg}]}
  box: {move_boxes: [{box: 0, by: [0, -0.3]}]}
  people: {people: [{path: [[3, 1], [3, 3]], speed: 1.0, texture: smarties.png}]}
  lamp: {lamps_off: [{at: [1.8, 1.2], radius: 1.5, depth: 0.5}]}
  light: {light_intensity: 0.8}
  wall_box: {move_boxes: [{box: 0, by: [1.3, 0]}]}
)";

World room(const std::string& scene) {
  World w = worldFromYaml(kRoom, "scenes.yaml");
  applyScene(w, scene);
  return w;
}

// The bounding box (px, clipped to the image, grown by 1 px) of world points' projections.
cv::Rect projectedBox(const Pose2& cam, const CameraModel& m,
                      const std::vector<Eigen::Vector3d>& points) {
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& p : points) {
    const auto uv = projectPoint(cam, m, p);
    REQUIRE(uv);
    u0 = std::min(u0, uv->x());
    u1 = std::max(u1, uv->x());
    v0 = std::min(v0, uv->y());
    v1 = std::max(v1, uv->y());
  }
  const int a = std::max(0, static_cast<int>(std::floor(u0)) - 1);
  const int b = std::min(m.width - 1, static_cast<int>(std::ceil(u1)) + 1);
  const int c = std::max(0, static_cast<int>(std::floor(v0)) - 1);
  const int d = std::min(m.height - 1, static_cast<int>(std::ceil(v1)) + 1);
  return cv::Rect(a, c, b - a + 1, d - c + 1);
}

std::vector<Eigen::Vector3d> boxCorners(const Box& b) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& c : b.corners())
    for (double z : {0.0, b.height}) out.emplace_back(c.x(), c.y(), z);
  return out;
}

// Mean absolute difference inside `inside`, and the largest outside it.
std::pair<double, double> diffInOut(const cv::Mat& a, const cv::Mat& b, const cv::Rect& inside) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const double in = cv::mean(d(inside))[0];
  d(inside).setTo(0);
  double out_max = 0;
  cv::minMaxLoc(d, nullptr, &out_max);
  return {in, out_max};
}

cv::Mat view(const World& w, const Pose2& cam, double t = 0.0) {
  RenderEffects fx;
  fx.time_s = t;
  return renderCamera(w, cam, w.explorer_camera, {}, fx, nullptr);
}

}  // namespace

TEST_CASE("a person walks the path there and back", "[sim][scene]") {
  Person p;
  p.path = {{0, 0}, {2, 0}, {2, 1}};
  p.speed = 0.5;
  CHECK(p.poseAt(0).translation().isApprox(Eigen::Vector2d(0, 0)));
  CHECK(p.poseAt(2).translation().isApprox(Eigen::Vector2d(1, 0)));
  CHECK(p.poseAt(2).theta == Approx(0.0));
  CHECK(p.poseAt(5).translation().isApprox(Eigen::Vector2d(2, 0.5)));
  CHECK(p.poseAt(7).translation().isApprox(Eigen::Vector2d(2, 0.5)));  // on the way back
  CHECK(p.poseAt(7).theta == Approx(-kPi / 2));
  CHECK(p.poseAt(12).translation().isApprox(Eigen::Vector2d(0, 0)));  // back at the start
}

TEST_CASE("each change of a scene shows where it is seen and nowhere else", "[sim][scene]") {
  const World mapped = room("mapped");
  const Pose2 cam(1.5, 2.0, 0.0);  // looking east at the poster and the box
  const CameraModel& m = mapped.explorer_camera;
  const cv::Mat before = view(mapped, cam);

  SECTION("a poster replaced") {
    const World w = room("poster");
    const cv::Rect r =
        projectedBox(cam, m, {{6, 1.5, 0.7}, {6, 2.3, 0.7}, {6, 1.5, 1.3}, {6, 2.3, 1.3}});
    const auto [in, out] = diffInOut(before, view(w, cam), r);
    CHECK(in > 20.0);
    CHECK(out == 0.0);
  }
  SECTION("a box moved by 30 cm") {
    const World w = room("box");
    CHECK((w.boxes[0].center - mapped.boxes[0].center).norm() == Approx(0.3));
    auto pts = boxCorners(mapped.boxes[0]);
    for (const auto& p : boxCorners(w.boxes[0])) pts.push_back(p);
    const auto [in, out] = diffInOut(before, view(w, cam), projectedBox(cam, m, pts));
    CHECK(in > 10.0);
    CHECK(out == 0.0);
  }
  SECTION("a person walking through the view") {
    const World w = room("people");
    REQUIRE(w.people.size() == 1);
    for (double t : {0.5, 1.2}) {
      const Pose2 at = w.people[0].poseAt(t);
      std::vector<Eigen::Vector3d> pts;
      for (int k = 0; k < 16; ++k)
        for (double z : {0.0, 1.75}) {
          pts.emplace_back(at.x + 0.2 * std::cos(k * kPi / 8), at.y + 0.2 * std::sin(k * kPi / 8),
                           z);
        }
      INFO("t = " << t);
      const auto [in, out] = diffInOut(before, view(w, cam, t), projectedBox(cam, m, pts));
      CHECK(in > 15.0);
      CHECK(out == 0.0);
    }
    // The person moves.
    CHECK(cv::norm(view(w, cam, 0.5), view(w, cam, 1.2), cv::NORM_L1) > 1000.0);
  }
  SECTION("a lamp switched off") {
    const World w = room("lamp");
    // Looking away from the lamp, from farther than its radius: nothing seen changes.
    const Pose2 away(4.5, 2.0, 0.0);
    CHECK(cv::norm(view(mapped, away), view(w, away), cv::NORM_INF) == 0.0);
    // Looking at it (up, at the ceiling around it): darker, its panel dark.
    const Pose2 towards(4.5, 1.2, kPi);
    CameraModel up = m;
    up.tilt = tether::common::deg2rad(25.0);
    const cv::Mat a = renderCamera(mapped, towards, up, {}, {}, nullptr);
    const cv::Mat b = renderCamera(w, towards, up, {}, {}, nullptr);
    CHECK(cv::mean(b)[0] < 0.9 * cv::mean(a)[0]);
    const auto panel = projectPoint(towards, up, {1.8, 1.2, mapped.appearance.ceiling_height});
    REQUIRE(panel);
    REQUIRE(panel->x() >= 0);
    REQUIRE(panel->y() >= 0);
    REQUIRE(panel->x() < up.width);
    REQUIRE(panel->y() < up.height);
    const int pu = static_cast<int>(panel->x()), pv = static_cast<int>(panel->y());
    CHECK(a.at<uint8_t>(pv, pu) > 200);
    CHECK(b.at<uint8_t>(pv, pu) < 200);
  }
  SECTION("the light dimmer everywhere") {
    const World w = room("light");
    const cv::Mat b = view(w, cam);
    double sa = 0, sb = 0;
    for (int v = 0; v < b.rows; ++v)
      for (int u = 0; u < b.cols; ++u) {
        const int x = before.at<uint8_t>(v, u);
        if (x > 30 && x < 240) {  // lit surfaces, not the lamps
          sa += x;
          sb += b.at<uint8_t>(v, u);
        }
      }
    CHECK(sb / sa == Approx(0.8).margin(0.01));
  }
}

TEST_CASE("a world without a declared changed scene derives one", "[sim][scene]") {
  World w = loadWorld("open_lab");
  const World mapped = w;
  const SceneVariant s = deriveChangedScene(w);
  CHECK(s.lamps_off.size() == 1);
  CHECK(s.people.size() == 2 * mapped.rooms.size());
  REQUIRE(s.box_moves.size() == 1);
  CHECK(s.box_moves[0].by.norm() == Approx(0.3));
  REQUIRE(s.poster_swaps.size() == 1);
  for (const auto& wall : mapped.walls)
    for (const auto& p : wall.posters) CHECK(p.texture != s.poster_swaps[0].texture);
  applyScene(w, "changed");
  CHECK(w.scene == "changed");
  CHECK(w.people.size() == s.people.size());
  CHECK(w.appearance.light_intensity == Approx(0.8));
  const auto& swap = s.poster_swaps[0];
  CHECK(w.walls[swap.wall].posters[swap.poster].texture == swap.texture);
  CHECK(w.textures->find(swap.texture) != nullptr);
  // Walls, rooms and robots' places are untouched.
  CHECK(w.walls.size() == mapped.walls.size());
  CHECK(w.explorer_start.x == mapped.explorer_start.x);
}

TEST_CASE("scene errors name the world, the scene and the problem", "[sim][scene]") {
  World w = worldFromYaml(kRoom, "scenes.yaml");
  CHECK_THROWS_WITH(applyScene(w, "night"), Catch::Contains("scenes.yaml") &&
                                                Catch::Contains("night") &&
                                                Catch::Contains("people"));
  CHECK_THROWS_WITH(applyScene(w, "wall_box"), Catch::Contains("box 0"));
  CHECK(sceneNames(w).front() == "mapped");
  CHECK_THROWS_WITH(
      worldFromYaml(std::string(kRoom) + "  mapped: {light_intensity: 0.5}\n", "m.yaml"),
      Catch::Contains("mapped"));
  CHECK_THROWS_WITH(
      worldFromYaml(std::string(kRoom) + "  bad: {move_boxes: [{box: 3, by: [0, 1]}]}\n", "b.yaml"),
      Catch::Contains("box"));
}
