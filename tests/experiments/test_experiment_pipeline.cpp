// The experiment's evaluation half end to end on a small map learned from rendered images of
// the `lab` world (no mapping session: 9 x 9 training poses 12.5 cm apart looking north):
// localization at random positions with the baselines, the random walk, and the written
// results, tables and figures.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/angle.h"
#include "experiments/experiment_mapping.h"
#include "experiments/experiment_runner.h"
#include "experiments/experiment_stats.h"
#include "learning/map_learner.h"
#include "sim/camera_renderer.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"

using namespace tether;
using namespace tether::experiments;
namespace fs = std::filesystem;

namespace {

const MappedEnvironment& renderedLab() {
  static const MappedEnvironment env = [] {
    MappedEnvironment e;
    e.world = sim::loadWorld("lab");
    const sim::CameraModel& model = e.world.explorer_camera;
    e.training.camera = landmarks::CameraInfo::of(model.width, model.height, model.intrinsics());
    std::mt19937_64 rng(21);
    std::normal_distribution<double> jitter(0.0, common::deg2rad(0.3));
    sim::RenderEffects fx;
    fx.noise_sigma = 2.0;
    for (int iy = 0; iy < 9; ++iy) {
      for (int ix = 0; ix < 9; ++ix) {
        learning::TrainingImage ti;
        ti.pose = common::Pose2(1.5 + 0.125 * ix, 1.5 + 0.125 * iy, common::kPi / 2 + jitter(rng));
        ti.image = sim::renderCamera(e.world, ti.pose, e.world.explorer_camera, {}, fx, &rng);
        ti.heading_id = 1;
        e.training.images.push_back(ti);
        e.training_positions.push_back(ti.pose.translation());
      }
    }
    e.map = learning::learnMap(e.training, learning::groupByHeading(e.training.images),
                               e.training.camera, learning::LearnParams{})
                .map;
    return e;
  }();
  return env;
}

fs::path tempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("tether_test_experiment_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST_CASE("positions experiment on a rendered map: vision beats retrieval, files written",
          "[experiment]") {
  const MappedEnvironment& env = renderedLab();
  REQUIRE(env.map.landmarkCount() >= 10);
  ExperimentSpec spec = experimentSpec(ExperimentKind::kExp2, true, 5);
  spec.spacing = 0.125;  // the rendered grid's: test positions within 12.5 cm of it
  spec.positions = 8;
  spec.clearance = 0.3;
  const fs::path out = tempDir("positions");
  spec.views_dir = (out / "views").string();
  const ExperimentOutcome o = evaluateExperiment(spec, env, out.string(), "rendered", "memory");
  const auto& s = o.results["summary"];
  CHECK(s["positions"] == 8);
  CHECK(s["no_tracker"] == 0);
  // The tracker's estimate is the reference the paper uses: it must be near the truth.
  CHECK(s["tracker_vs_truth"]["max_cm"].get<double>() < 2.0);
  const int rejected = s["rejected"];
  CHECK(rejected <= 3);
  const auto& v = s["vision_vs_truth"];
  REQUIRE(v["n"].get<int>() >= 5);
  CHECK(v["mean_cm"].get<double>() < 4.0);
  CHECK(v["max_cm"].get<double>() < 10.0);
  // Against the tracker the numbers agree with those against the truth within the tracker's
  // error.
  CHECK(std::abs(s["vision_vs_tracker"]["mean_cm"].get<double>() - v["mean_cm"].get<double>()) <
        2.0);
  // Retrieval can only answer training poses: a few cm off on a 12.5 cm grid, never 0 on
  // average.
  const double nn = s["nn_retrieval_vs_truth"]["mean_cm"];
  CHECK(nn > 1.0);
  CHECK(nn < 20.0);
  CHECK(v["mean_cm"].get<double>() < nn);
  // The map has only the north direction: no other views can be fused.
  CHECK(s["mean_views_fused"].get<double>() == Approx(1.0));
  CHECK(o.metrics.contains("mean_cm"));
  CHECK(o.metrics.contains("four_view_mean_cm"));
  // The structure-based peer ran beside tether on the same views, with its map saved.
  CHECK(o.metrics["features_views"] == 8);
  CHECK(o.metrics["features_rejected"].get<int>() <= 3);
  CHECK(o.metrics["features_truth_mean_cm"].get<double>() < 5.0);
  CHECK(o.metrics["features_map_mb"].get<double>() > 0.0);
  CHECK(fs::exists(out / "features.tfm"));
  // The map has landmarks at every test position's true pose; an accepted estimate had them.
  // Nor is any of them featureless: tiny's walls are textured everywhere.
  int featureless_rejected = 0;
  for (const auto& t : o.results["trials"]) {
    if (t["vision"]["accepted"].get<bool>()) CHECK(t["vision"]["landmarks_at_truth"] >= 5);
    CHECK_FALSE(t["vision"]["featureless"].get<bool>());
    CHECK(t["vision"]["textured_fraction"].get<double>() > 0.05);
    featureless_rejected += t["vision"]["featureless"].get<bool>() && !t["vision"]["accepted"];
  }
  CHECK(s["rejected_unmapped"].get<int>() <= rejected);
  CHECK(s["rejected_featureless"].get<int>() == featureless_rejected);
  // The covariance consistency of the accepted fixes: counted, bounded, and the EKF's floor
  // only makes them cover more.
  const auto& nees = s["one_view_nees"];
  CHECK(nees["n"].get<int>() == s["positions"].get<int>() - rejected);
  CHECK(nees["share_within_95"].get<double>() >= 0.0);
  CHECK(nees["share_within_95"].get<double>() <= 1.0);
  CHECK(s["one_view_fix_nees"]["share_within_95"].get<double>() >=
        nees["share_within_95"].get<double>());
  CHECK(s["one_view_fix_nees"]["median_nees"].get<double>() <= nees["median_nees"].get<double>());
  // The threshold sweep: the applied threshold reproduces the rejections, and a higher
  // threshold never rejects fewer.
  const auto& sweep = o.results["threshold_sweep"];
  REQUIRE(sweep.size() == 41);
  for (size_t k = 1; k < sweep.size(); ++k) CHECK(sweep[k]["rejected"] >= sweep[k - 1]["rejected"]);
  CHECK(sweep[20]["rejected"] == rejected);
  CHECK(fs::exists(out / "threshold_sweep.png"));
  CHECK(fs::exists(out / "map_coverage.png"));
  // Every test view is written (one per position: only the north direction is mapped).
  int views = 0;
  for (const auto& e : fs::directory_iterator(out / "views"))
    views += e.path().extension() == ".png";
  CHECK(views == 8);
  CHECK(fs::exists(out / "results.md"));
  CHECK(fs::exists(out / "results.json"));
  CHECK(fs::exists(out / "fig_1_12a_positions.png"));
  std::ifstream md(out / "results.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(text.find("**paper** (vision) | 89 | 4 of 93 | 17.0 | 7.7 | 15.0") != std::string::npos);
  CHECK(text.find("nearest-neighbour") != std::string::npos);
  fs::remove_all(out);

  // Other localizer parameters (tether-experiment --localize-params) are used and reported:
  // a threshold no view reaches rejects every one, for that reason.
  spec.positions = 3;
  spec.views_dir.clear();
  spec.localizer.acceptance.min_log_likelihood_ratio = 1e6;
  spec.localizer_params_file = "strict.yaml";
  const ExperimentOutcome strict =
      evaluateExperiment(spec, env, out.string(), "rendered", "memory");
  CHECK(strict.results["summary"]["rejected"] == 3);
  CHECK(strict.results["localizer_params_file"] == "strict.yaml");
  for (const auto& t : strict.results["trials"])
    CHECK(t["vision"]["reason"].get<std::string>().find("log-likelihood ratio") == 0);
  CHECK(strict.markdown.find("localizer parameters from `strict.yaml`") != std::string::npos);
  fs::remove_all(out);
}

TEST_CASE("random walk on a rendered map: the estimates, odometry starts at the tracker",
          "[experiment]") {
  const MappedEnvironment& env = renderedLab();
  ExperimentSpec spec = experimentSpec(ExperimentKind::kWalk, true, 3);
  spec.spacing = 0.125;
  spec.walk_steps = 3;
  spec.clearance = 0.3;
  const fs::path out = tempDir("walk");
  const ExperimentOutcome o = evaluateExperiment(spec, env, out.string(), "rendered", "memory");
  const auto& stops = o.results["walk"]["stops"];
  REQUIRE(stops.size() == 4);
  // Stop 0: the odometry and the EKF start at the tracker's estimate.
  for (int i = 0; i < 2; ++i) {
    CHECK(stops[0]["odometry"][i].get<double>() ==
          Approx(stops[0]["tracker"][i].get<double>()).margin(1e-6));
  }
  int accepted = 0;
  for (const auto& s : stops) {
    CHECK(s["reached"].get<bool>());
    const common::Pose2 truth(s["truth"][0], s["truth"][1], s["truth"][2]);
    const common::Pose2 fused(s["fused"][0], s["fused"][1], s["fused"][2]);
    CHECK(positionErrorCm(fused, truth) < 5.0);
    // The mission's verdict on the stop's fix: fused, gated by its EKF, or rejected before.
    const std::string outcome = s["fix_outcome"];
    CHECK(s["fix_used"].get<bool>() == (outcome == "used"));
    CHECK(s["vision_accepted"].get<bool>() == (outcome != "rejected_by_localizer"));
    const auto& again = s["look_again"];
    if (s["vision_accepted"].get<bool>()) {
      ++accepted;
      const common::Pose2 vis(s["vision"][0], s["vision"][1], s["vision"][2]);
      CHECK(positionErrorCm(vis, truth) < 8.0);
      // Accepted at once: no second look.
      CHECK(again["views"] == 1);
      CHECK(again["pose"] == s["vision"]);
    } else {
      CHECK(again["views"].get<int>() > 1);
    }
    if (again["accepted"].get<bool>()) {
      const common::Pose2 p(again["pose"][0], again["pose"][1], again["pose"][2]);
      CHECK(positionErrorCm(p, truth) < 8.0);
    }
  }
  CHECK(accepted >= 3);
  CHECK(o.metrics.contains("vision_look_again_end_cm"));
  // The peer on the same images, and the same EKF fed by its fixes: near the truth too.
  int peer_accepted = 0;
  for (const auto& s : stops) {
    REQUIRE(s.contains("features"));
    const auto& f = s["features"];
    const common::Pose2 truth(s["truth"][0], s["truth"][1], s["truth"][2]);
    const common::Pose2 fused(f["fused"][0], f["fused"][1], f["fused"][2]);
    CHECK(positionErrorCm(fused, truth) < 5.0);
    CHECK(f["fix_used"].get<bool>() == (f["fix_outcome"] == "used"));
    if (!f["accepted"].get<bool>()) continue;
    ++peer_accepted;
    const common::Pose2 fix(f["pose"][0], f["pose"][1], f["pose"][2]);
    CHECK(positionErrorCm(fix, truth) < 5.0);
  }
  CHECK(peer_accepted >= 3);
  CHECK(o.metrics["features_accepted_stops"] == peer_accepted);
  CHECK(o.metrics["stops"] == 4);
  REQUIRE(o.metrics["features_fused_end_cm"].is_number());
  CHECK(o.metrics["truth"]["features_fused_end_cm"].get<double>() < 5.0);
  CHECK(o.metrics["features_ms_per_image"].get<double>() > 0.0);
  CHECK(o.markdown.find("| peer (features) + odometry (the same EKF) |") != std::string::npos);
  const auto& m = o.metrics;
  REQUIRE(m["odometry_end_cm"].is_number());
  REQUIRE(m["fused_end_cm"].is_number());
  CHECK(m["truth"]["tracker_end_cm"].get<double>() < 2.0);
  CHECK(fs::exists(out / "fig_1_12b_walk.png"));
  CHECK(fs::exists(out / "results.md"));
  fs::remove_all(out);
}

TEST_CASE("a single-heading session is regrouped by world heading", "[experiment]") {
  learning::TrainingSet set;
  for (double th : {0.0, 0.02, 3.1, -3.1, 1.55}) {
    learning::TrainingImage ti;
    ti.pose = common::Pose2(0, 0, th);
    ti.heading_id = 0;
    set.images.push_back(ti);
  }
  REQUIRE(regroupSingleHeading(set));
  const auto groups = learning::groupByHeading(set.images, 4);
  REQUIRE(groups.size() == 3);
  CHECK(groups[0].members.size() == 2);  // 0 rad
  CHECK(groups[1].members.size() == 1);  // pi/2
  CHECK(groups[2].members.size() == 2);  // pi
  // Several ids already: left alone.
  set.images[0].heading_id = 0;
  set.images[1].heading_id = 1;
  CHECK_FALSE(regroupSingleHeading(set));
}

TEST_CASE("a camera with lens errors is calibrated as a user calibrates it, a perfect one is not",
          "[experiment][calibration]") {
  const ExperimentSpec spec = experimentSpec(ExperimentKind::kExp2, true, 1);
  const std::string bin = std::string(TETHER_BINARY_DIR) + "/bin";
  sim::World world = sim::loadWorld("tiny");
  sim::applySensorProfile(world, sim::SensorProfile::kIdeal);
  const fs::path dir = tempDir("calibration");
  CHECK_FALSE(calibrateExplorerCamera(spec, world, "tiny", bin, dir));
  CHECK_FALSE(fs::exists(dir / "camera.yaml"));

  ExperimentSpec realistic = spec;
  realistic.profile = sim::SensorProfile::kRealistic;
  sim::applySensorProfile(world, sim::SensorProfile::kRealistic);
  const auto cal = calibrateExplorerCamera(realistic, world, "tiny", bin, dir);
  REQUIRE(cal);
  CHECK(fs::exists(dir / "camera.yaml"));
  // The lens the simulator renders with, recovered from its chessboard images.
  const sim::CameraModel& cam = world.explorer_camera;
  const common::CameraIntrinsics truth = cam.trueIntrinsics();
  CHECK(cal->intrinsics.fx == Approx(truth.fx).epsilon(0.01));
  CHECK(cal->intrinsics.cx == Approx(truth.cx).margin(2.0));
  CHECK(cal->intrinsics.cy == Approx(truth.cy).margin(2.0));
  CHECK(cal->distortion[0] == Approx(cam.errors.distortion.k1).margin(0.05));
  // The file is reused, not made again.
  const auto again = calibrateExplorerCamera(realistic, world, "tiny", "/nonexistent", dir);
  REQUIRE(again);
  CHECK(again->intrinsics.fx == cal->intrinsics.fx);
}
