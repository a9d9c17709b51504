// The structure-based peer end to end on rendered captures of the tiny world: a map built from
// the tiny-map fixture's captures (known poses, as the tether gives them), then views rendered
// at random free poses, each localized alone.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "common/angle.h"
#include "features/feature_localizer.h"
#include "features/feature_map_builder.h"
#include "planner/world_floor_map.h"
#include "sim/camera_renderer.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"
#include "tests/explorer_robot/tiny_map_fixture.h"

using namespace tether;

namespace {

struct Views {
  std::vector<common::Pose2> truth;
  std::vector<cv::Mat> images;
};

// Views at free poses of the mapped area, looking along one of the four headings (±5°).
Views tinyViews(int n, uint64_t seed) {
  const sim::World world = sim::loadWorld("tiny");
  planner::FloorMap floor = planner::floorMapFromWorld(world);
  floor.keep_out = {{world.base_start.translation(), world.base.radius}};
  const sim::RobotBody base = sim::robotBody(world.base, world.base_start);
  std::mt19937_64 rng(seed);
  const auto [lo, hi] = floor.bounds();
  std::uniform_real_distribution<double> ux(lo.x() + 0.3, hi.x() - 0.3),
      uy(lo.y() + 0.3, hi.y() - 0.3), turn(-common::deg2rad(5), common::deg2rad(5));
  std::uniform_int_distribution<int> heading(0, 3);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  Views v;
  while (static_cast<int>(v.truth.size()) < n) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (!floor.isFree(p, 0.3)) continue;
    const common::Pose2 pose(p.x(), p.y(), heading(rng) * common::kPi / 2 + turn(rng));
    v.truth.push_back(pose);
    v.images.push_back(sim::renderCamera(world, pose, world.explorer_camera, {base}, fx, &rng));
  }
  return v;
}

// The tiny world with its camera rocking on the floor and mounted off by the realistic
// profile's 1 cm and 1° (the photometric and lens sources off: no calibration needed).
sim::World rockingTiny() {
  sim::World world = sim::loadWorld("tiny");
  sim::applySensorProfile(world, sim::SensorProfile::kRealistic);
  sim::switchOffErrorSources(world, {"distortion", "principal_point_offset_px", "vignetting",
                                     "auto_exposure", "jpeg_quality", "rolling_shutter_s"});
  return world;
}

// Captures on a grid at the four headings, and random test views, of that camera.
void rockingImages(learning::TrainingSet* set, Views* views) {
  const sim::World world = rockingTiny();
  const sim::CameraModel& cam = world.explorer_camera;
  planner::FloorMap floor = planner::floorMapFromWorld(world);
  floor.keep_out = {{world.base_start.translation(), world.base.radius}};
  const sim::RobotBody base = sim::robotBody(world.base, world.base_start);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  std::mt19937_64 rng(9);
  set->camera = landmarks::CameraInfo::fromHfov(cam.width, cam.height, cam.hfov);
  const auto [lo, hi] = floor.bounds();
  for (int h = 0; h < 4; ++h)
    for (double y = lo.y() + 0.25; y <= hi.y() - 0.25; y += 0.2)
      for (double x = lo.x() + 0.25; x <= hi.x() - 0.25; x += 0.2) {
        if (!floor.isFree({x, y}, 0.25)) continue;
        learning::TrainingImage ti;
        ti.pose = common::Pose2(x, y, h * common::kPi / 2);
        ti.image = sim::renderCamera(world, ti.pose, cam, {base}, fx, &rng);
        ti.heading_id = h;
        set->images.push_back(std::move(ti));
      }
  std::uniform_real_distribution<double> ux(lo.x() + 0.3, hi.x() - 0.3),
      uy(lo.y() + 0.3, hi.y() - 0.3), turn(-common::deg2rad(5), common::deg2rad(5));
  std::uniform_int_distribution<int> heading(0, 3);
  while (views->truth.size() < 16) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (!floor.isFree(p, 0.3)) continue;
    const common::Pose2 pose(p.x(), p.y(), heading(rng) * common::kPi / 2 + turn(rng));
    views->truth.push_back(pose);
    views->images.push_back(sim::renderCamera(world, pose, cam, {base}, fx, &rng));
  }
}

// The fixture's captures at 20 cm, rendered once for the test cases of this file.
const learning::TrainingSet& tinyCaptures() {
  static const learning::TrainingSet set = [] {
    testing::TinyMapOptions o;
    o.spacing_m = 0.2;
    return testing::renderTinyCaptures(o);
  }();
  return set;
}

// Runs a command, returns its stdout; *code its exit status.
std::string run(const std::string& cmd, int* code) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  char buf[4096];
  while (pipe && std::fgets(buf, sizeof buf, pipe.get())) out += buf;
  *code = pclose(pipe.release());
  return out;
}

}  // namespace

TEST_CASE("the peer localizes views of the tiny world within 5 cm", "[features]") {
  const learning::TrainingSet& set = tinyCaptures();
  features::BuildParams bp;
  features::BuildStats stats;
  const features::FeatureMap map = features::buildFeatureMap(set, set.camera, bp, &stats);
  INFO(stats.images << " images, " << stats.keypoints << " keypoints, " << stats.pairs << " pairs, "
                    << stats.matches << " matches, " << stats.tracks << " tracks, " << stats.points
                    << " points");
  REQUIRE(map.points.size() > 500);
  // The mapped points lie in the room (2.5 m x 2 m, walls 2.5 m high), none far outside.
  int outside = 0;
  for (const auto& p : map.points) {
    const auto& x = p.position;
    outside +=
        x.x() < -0.1 || x.x() > 2.6 || x.y() < -0.1 || x.y() > 2.1 || x.z() < -0.5 || x.z() > 2.3;
  }
  CHECK(outside < static_cast<int>(map.points.size()) / 50);

  const Views views = tinyViews(16, 11);
  for (const auto solver : {features::Solver::kPlanar, features::Solver::kP3p}) {
    features::FeatureLocalizerParams lp;
    lp.solver = solver;
    const features::FeatureLocalizer loc(map, lp);
    int accepted = 0, within = 0;
    for (size_t k = 0; k < views.truth.size(); ++k) {
      const auto fix = loc.localize(views.images[k], views.truth[k].theta);
      if (!fix.accepted) continue;
      ++accepted;
      const double err = common::poseError(fix.pose, views.truth[k]).head<2>().norm();
      INFO(features::solverName(solver)
           << " view " << k << ": " << fix.inliers << " inliers, " << 100 * err << " cm");
      CHECK(err < 0.05);
      within += err < 0.05;
    }
    INFO(features::solverName(solver) << ": " << accepted << " of 16 accepted");
    CHECK(accepted >= 13);
  }
  // Without a hint too, and a view of another world's size is refused.
  const features::FeatureLocalizer loc(map);
  const auto fix = loc.localize(views.images[0]);
  CHECK(fix.accepted);
  CHECK(common::poseError(fix.pose, views.truth[0]).head<2>().norm() < 0.05);
  CHECK_THROWS_AS(loc.localize(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST_CASE("tether-map-features and tether-localize --method features on an image folder",
          "[features]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tether_test_feature_programs";
  fs::remove_all(dir);
  fs::create_directories(dir / "images");
  const learning::TrainingSet& set = tinyCaptures();
  {
    std::ofstream poses(dir / "images" / "poses.csv");
    poses << "file,x,y,theta,heading_id\n";
    for (size_t k = 0; k < set.images.size(); ++k) {
      const std::string name = "img_" + std::to_string(k) + ".png";
      REQUIRE(cv::imwrite((dir / "images" / name).string(), set.images[k].image));
      const auto& p = set.images[k].pose;
      poses << name << "," << p.x << "," << p.y << "," << p.theta << "," << set.images[k].heading_id
            << "\n";
    }
  }
  const Views views = tinyViews(2, 23);
  for (int k = 0; k < 2; ++k)
    REQUIRE(cv::imwrite((dir / ("view" + std::to_string(k) + ".png")).string(), views.images[k]));
  const std::string bin = std::string(TETHER_BINARY_DIR) + "/bin/";
  int code = 0;
  const std::string stats = run(bin + "tether-map-features '" + (dir / "images").string() +
                                    "' --out '" + (dir / "m.tfm").string() + "' 2>/dev/null",
                                &code);
  REQUIRE(code == 0);
  const auto js = nlohmann::json::parse(stats);
  CHECK(js["points"].get<int>() > 500);
  CHECK(js["map_bytes"].get<long>() == static_cast<long>(fs::file_size(dir / "m.tfm")));

  const std::string out = run(
      bin + "tether-localize --method features --map '" + (dir / "m.tfm").string() +
          "' --heading-hint " + std::to_string(views.truth[0].theta) + " '" +
          (dir / "view0.png").string() + "' '" + (dir / "missing.png").string() + "' 2>/dev/null",
      &code);
  CHECK(WEXITSTATUS(code) == 2);  // one image could not be read
  std::istringstream lines(out);
  std::string line;
  REQUIRE(std::getline(lines, line));
  const auto j = nlohmann::json::parse(line);
  CHECK(j["method"] == "features");
  CHECK(j["solver"] == "planar_attitude");
  CHECK(j["accepted"] == true);
  CHECK(j["covariance"].size() == 9);
  CHECK(j["inliers"].get<int>() >= 12);
  CHECK(std::hypot(j["pose"]["x"].get<double>() - views.truth[0].x,
                   j["pose"]["y"].get<double>() - views.truth[0].y) < 0.05);
  REQUIRE(std::getline(lines, line));
  CHECK_THAT(nlohmann::json::parse(line)["error"].get<std::string>(),
             Catch::Contains("missing.png"));
  // A landmark map is not a feature map: the error names the file.
  run(bin + "tether-localize --method features --map '" + (dir / "images" / "poses.csv").string() +
          "' x.png 2>'" + (dir / "err.txt").string() + "'",
      &code);
  CHECK(WEXITSTATUS(code) == 1);
  std::ifstream err(dir / "err.txt");
  const std::string msg((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  CHECK_THAT(msg, Catch::Contains("poses.csv") && Catch::Contains("not a tether-feature-map"));
  fs::remove_all(dir);
}

TEST_CASE("a rocking camera: each capture's attitude refined, the pitch and roll left free",
          "[features]") {
  learning::TrainingSet set;
  Views views;
  rockingImages(&set, &views);
  features::BuildParams bp;
  bp.attitude_passes = 0;
  features::BuildStats level;
  const features::FeatureMap as_tethered = features::buildFeatureMap(set, set.camera, bp, &level);
  bp.attitude_passes = 3;
  features::BuildStats refined;
  const features::FeatureMap map = features::buildFeatureMap(set, set.camera, bp, &refined);
  INFO(refined.images << " images; points " << level.points << " as tethered, " << refined.points
                      << " refined; capture rms " << refined.capture_rms_before_px << " -> "
                      << refined.capture_rms_after_px << " px, corrections "
                      << refined.attitude_correction_deg << " deg rms");
  // About 1° of rocking and 1° of mount error per axis: several pixels at 277 px focal length,
  // taken out to about the features' own error.
  CHECK(refined.capture_rms_before_px > 2.5);
  CHECK(refined.capture_rms_after_px < 1.2);
  CHECK(refined.attitude_correction_deg > 0.7);
  CHECK(refined.attitude_correction_deg < 3.0);
  CHECK(refined.points > level.points * 3 / 2);

  features::FeatureLocalizerParams lp;  // planar_attitude
  const features::FeatureLocalizer loc(map, lp);
  int accepted = 0, far = 0;
  double sum = 0.0;
  for (size_t k = 0; k < views.truth.size(); ++k) {
    const auto fix = loc.localize(views.images[k], views.truth[k].theta);
    if (!fix.accepted) continue;
    ++accepted;
    const double err = common::poseError(fix.pose, views.truth[k]).head<2>().norm();
    UNSCOPED_INFO("view " << k << ": " << fix.inliers << " inliers, " << 100 * err << " cm");
    far += err >= 0.05;
    sum += err < 0.05 ? err : 0.0;
  }
  CHECK(accepted >= 13);
  // A close view of one flat, evenly textured wall can slide along it with many inliers
  // (features/README.md); at most 2 of the 16 views here do.
  CHECK(far <= 2);
  if (accepted > far) CHECK(sum / (accepted - far) < 0.025);
  // The planar solver, its attitude fixed at the mount's, cannot follow the rocking views.
  lp.solver = features::Solver::kPlanar;
  const features::FeatureLocalizer fixed(map, lp);
  int fixed_accepted = 0;
  for (size_t k = 0; k < views.truth.size(); ++k)
    fixed_accepted += fixed.localize(views.images[k], views.truth[k].theta).accepted;
  CHECK(fixed_accepted < accepted);
}
