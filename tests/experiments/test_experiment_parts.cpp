// The parts of the experiments: error statistics, the retrieval baseline, the observer (image
// and tracker estimate at a pose), the odometry tour, test positions and the specs.
#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "common/angle.h"
#include "experiments/demo_summary.h"
#include "experiments/experiment_consistency.h"
#include "experiments/experiment_mapping.h"
#include "experiments/experiment_observer.h"
#include "experiments/experiment_odometry_tour.h"
#include "experiments/experiment_peer.h"
#include "experiments/experiment_positions.h"
#include "experiments/experiment_retrieval.h"
#include "experiments/experiment_spec.h"
#include "experiments/experiment_stats.h"
#include "experiments/experiment_threshold_sweep.h"
#include "planner/world_floor_map.h"
#include "sim/camera_renderer.h"

using namespace tether;
using namespace tether::experiments;
using common::Pose2;
namespace fs = std::filesystem;

TEST_CASE("errorStats gives mean, axis means, min, max and median in cm", "[experiment]") {
  const std::vector<Pose2> est{{0.03, 0.04, 0.0}, {1.0, 1.0, 0.1}, {2.0, 2.1, 0.0}};
  const std::vector<Pose2> ref{{0.0, 0.0, 0.0}, {1.0, 1.0, 0.0}, {2.0, 2.0, 0.0}};
  const ErrorStats s = errorStats(est, ref);
  CHECK(s.n == 3);
  CHECK(s.mean_cm == Approx((5.0 + 0.0 + 10.0) / 3));
  CHECK(s.mean_x_cm == Approx(1.0));
  CHECK(s.mean_y_cm == Approx((4.0 + 10.0) / 3));
  CHECK(s.min_cm == Approx(0.0).margin(1e-9));
  CHECK(s.max_cm == Approx(10.0));
  CHECK(s.median_cm == Approx(5.0));
  CHECK(s.mean_heading_deg == Approx(common::rad2deg(0.1) / 3));
  CHECK(errorStats({}, {}).n == 0);
  CHECK_THROWS_AS(errorStats(est, {ref[0]}), std::invalid_argument);
}

TEST_CASE("consistencyStats: right covariances give NEES median 2.37 and 95 % in the bound",
          "[experiment][nees]") {
  // Errors drawn from N(0, P): the NEES is chi-square with 3 dof.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  Eigen::Matrix3d P;
  P << 4e-4, 1e-4, 0.0, 1e-4, 1e-4, 2e-5, 0.0, 2e-5, 1e-4;
  const Eigen::Matrix3d L = P.llt().matrixL();
  std::vector<Pose2> est, ref;
  std::vector<Eigen::Matrix3d> right, small;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d e = L * Eigen::Vector3d(g(rng), g(rng), g(rng));
    ref.emplace_back(1.0, 2.0, 0.5);
    est.emplace_back(1.0 + e(0), 2.0 + e(1), 0.5 + e(2));
    right.push_back(P);
    small.push_back(P / 4.0);  // claims half the standard deviation
  }
  const ConsistencyStats s = consistencyStats(est, right, ref);
  CHECK(s.n == 4000);
  CHECK(s.bound_95 == Approx(7.8147).epsilon(1e-4));
  CHECK(s.median_nees == Approx(2.366).epsilon(0.05));
  CHECK(s.share_within_95 == Approx(0.95).margin(0.01));
  const ConsistencyStats over = consistencyStats(est, small, ref);
  CHECK(over.median_nees == Approx(4 * s.median_nees).epsilon(1e-9));
  CHECK(over.share_within_95 < 0.6);
  // A covariance that is not positive definite cannot cover anything.
  const ConsistencyStats bad = consistencyStats({est[0]}, {Eigen::Matrix3d::Zero()}, {ref[0]});
  CHECK(bad.share_within_95 == 0.0);
  CHECK(consistencyStats({}, {}, {}).n == 0);
  CHECK_THROWS_AS(consistencyStats(est, {P}, ref), std::invalid_argument);
}

TEST_CASE("experiment specs carry the paper's setups and numbers", "[experiment]") {
  const auto e1 = experimentSpec(ExperimentKind::kExp1, false);
  CHECK(e1.world == "two_rooms");
  CHECK(e1.spacing == Approx(0.4));
  CHECK(e1.headings == 4);  // one forward heading leaves each direction too sparse (spec)
  REQUIRE(e1.evaluated_heading);
  CHECK(e1.positions == 21);
  CHECK(e1.four_views);
  const auto e2 = experimentSpec(ExperimentKind::kExp2, false);
  CHECK(e2.world == "open_lab");  // "a larger open area" (paper 1.6.2)
  CHECK(e2.spacing == Approx(0.25));
  CHECK(e2.headings == 4);
  CHECK(e2.positions == 93);
  CHECK(e2.four_views);
  REQUIRE(e2.evaluated_heading);
  CHECK(*e2.evaluated_heading == Approx(common::kPi / 2));
  const auto q = experimentSpec(ExperimentKind::kExp2, true);
  CHECK(q.positions < e2.positions);
  CHECK(q.world == "tiny");  // a world small enough to map in under a minute
  CHECK(q.headings == 4);
  CHECK(experimentSpec(ExperimentKind::kWalk, false).walk_steps == 7);
  CHECK(experimentSpec(ExperimentKind::kWalk, false).world == "open_lab");
  // Another world on request, named in the title; --quick already names its world.
  const auto lab = experimentSpec(ExperimentKind::kExp2, false, 1, "lab");
  CHECK(lab.world == "lab");
  CHECK(lab.spacing == Approx(0.25));
  CHECK(lab.title.find("(world lab)") != std::string::npos);
  CHECK(experimentSpec(ExperimentKind::kExp2, false, 1, "open_lab").title == e2.title);
  const auto quick_lab = experimentSpec(ExperimentKind::kExp2, true, 1, "lab");
  CHECK(quick_lab.world == "lab");
  CHECK(quick_lab.title.find("quick: world lab") != std::string::npos);
  CHECK(parseExperimentKind("walk") == ExperimentKind::kWalk);
  CHECK_THROWS_AS(parseExperimentKind("exp3"), std::invalid_argument);
}

TEST_CASE("the observer's tracker estimate is the laser tracker's, close to the truth",
          "[experiment]") {
  ExperimentObserver obs(sim::loadWorld("lab"), 3);
  const Pose2 truth(2.6, 1.4, 0.7);
  const int station = obs.stationFor(truth.translation());
  CHECK(station == 0);
  const TrackerFix fix = obs.trackerFix(truth);
  REQUIRE(fix.explorer);
  CHECK(positionErrorCm(fix.explorer->pose, truth) < 2.0);
  CHECK(std::abs(common::angleDiff(fix.explorer->pose.theta, truth.theta)) < common::deg2rad(2.0));
  // Not a copy of the truth: the laser is noisy.
  CHECK(positionErrorCm(fix.explorer->pose, truth) > 1e-4);
  const cv::Mat img = obs.image(truth);
  CHECK(img.cols == obs.world().explorer_camera.width);
  CHECK(img.type() == CV_8UC1);
  // Two images at one pose differ (sensor noise, gain), as a revisit should.
  CHECK(cv::norm(img, obs.image(truth), cv::NORM_L1) > 0.0);
}

TEST_CASE("retrieval returns the training image seen from the nearest pose", "[experiment]") {
  const sim::World world = sim::loadWorld("lab");
  learning::TrainingSet set;
  std::mt19937_64 rng(4);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  for (int i = 0; i < 5; ++i) {
    for (int k = 0; k < 2; ++k) {
      learning::TrainingImage ti;
      ti.pose = Pose2(1.5 + 0.3 * i, 2.0, k == 0 ? common::kPi / 2 : 0.0);
      ti.image = sim::renderCamera(world, ti.pose, world.explorer_camera, {}, fx, &rng);
      set.images.push_back(ti);
    }
  }
  const NearestImageRetrieval nn(set);
  CHECK(nn.size() == 10);
  fx.gain = 1.1;
  fx.offset = 5.0;
  const Pose2 q(2.12, 2.03, common::kPi / 2 + 0.01);  // nearest training pose: index 4 (x = 2.1)
  const cv::Mat img = sim::renderCamera(world, q, world.explorer_camera, {}, fx, &rng);
  const RetrievalResult r = nn.query(img, common::kPi / 2);
  CHECK(r.index == 4);
  CHECK(r.correlation > 0.8);
  // With a heading hint the other direction's images are never answered.
  const RetrievalResult e = nn.query(img, 0.0);
  REQUIRE(e.index >= 0);
  CHECK(set.images[e.index].pose.theta == Approx(0.0));
  CHECK_THROWS_AS(nn.query(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
}

TEST_CASE("the odometry tour is exact without errors and drifts with them", "[experiment]") {
  const std::vector<Pose2> truth{{1, 1, 0}, {3, 1, 1.5}, {3, 3, -2.0}, {1, 2, 0.5}, {2, 4, 3.0}};
  sim::RobotSpec perfect;
  perfect.odometry = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0};
  const auto exact = odometryTour(truth, truth.front(), perfect, 1);
  REQUIRE(exact.size() == truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    CHECK(positionErrorCm(exact[i], truth[i]) < 0.01);
    CHECK(std::abs(common::angleDiff(exact[i].theta, truth[i].theta)) < 1e-6);
  }
  // Started elsewhere: the estimate carries the start's offset.
  const Pose2 start(1.1, 1.0, 0.0);
  CHECK(positionErrorCm(odometryTour(truth, start, perfect, 1)[1], Pose2(3.1, 1.0, 0)) < 0.01);
  const auto real = odometryTour(truth, truth.front(), sim::RobotSpec{}, 1);
  CHECK(positionErrorCm(real.front(), truth.front()) < 1e-6);
  CHECK(positionErrorCm(real.back(), truth.back()) > 1.0);
}

TEST_CASE("test positions lie in the mapped area and free space, repeatably", "[experiment]") {
  const sim::World world = sim::loadWorld("lab");
  const planner::FloorMap floor = planner::floorMapFromWorld(world);
  TestArea area;
  area.floor = &floor;
  area.training_positions = {{1.0, 1.0}, {1.5, 1.0}, {4.0, 3.5}};
  area.max_distance = 0.3;
  area.stations = {{4.0, 3.5}};
  area.min_station_distance = 0.2;
  const auto p = randomTestPositions(area, 25, 0.3, 9);
  REQUIRE(p.size() == 25);
  for (const auto& q : p) {
    double d = 1e9;
    for (const auto& t : area.training_positions) d = std::min(d, (t - q).norm());
    CHECK(d <= 0.3);
    CHECK(floor.isFree(q, 0.3));
    CHECK((q - area.stations[0]).norm() >= 0.2);
  }
  const auto again = randomTestPositions(area, 25, 0.3, 9);
  CHECK((again.front() - p.front()).norm() == Approx(0.0).margin(1e-12));
  CHECK((randomTestPositions(area, 25, 0.3, 10).front() - p.front()).norm() > 1e-6);
  area.training_positions = {{-5.0, -5.0}};
  CHECK_THROWS_AS(randomTestPositions(area, 3, 0.3, 1), std::runtime_error);
}

TEST_CASE("the threshold sweep rejects by ratio among estimates that pass the other tests",
          "[experiment]") {
  auto trial = [](double llr, bool passes, double err_x) {
    PositionTrial t;
    t.truth = common::Pose2(1.0, 1.0, 0.0);
    common::PoseWithCovariance fix;
    fix.pose = t.truth;
    t.tracker.explorer = fix;
    t.vision.pose = common::Pose2(1.0 + err_x, 1.0, 0.0);
    t.vision.log_likelihood_ratio = llr;
    t.vision.passes_except_ratio = passes;
    t.vision.accepted = passes && llr >= 20.0;
    return t;
  };
  // Ratios 5, 15, 25 pass the other tests (errors 30, 10, 2 cm); one fails them at ratio 50.
  const std::vector<PositionTrial> trials{trial(5, true, 0.30), trial(15, true, 0.10),
                                          trial(25, true, 0.02), trial(50, false, 1.0)};
  const auto sweep = sweepRatioThreshold(trials, {0.0, 10.0, 20.0, 30.0});
  REQUIRE(sweep.size() == 4);
  CHECK(sweep[0].rejected == 1);
  CHECK(sweep[0].vs_tracker.mean_cm == Approx((30.0 + 10.0 + 2.0) / 3.0));
  CHECK(sweep[1].rejected == 2);
  CHECK(sweep[1].vs_tracker.mean_cm == Approx(6.0));
  CHECK(sweep[2].rejected == 3);
  CHECK(sweep[2].vs_tracker.mean_cm == Approx(2.0));
  CHECK(sweep[3].rejected == 4);
  CHECK(sweep[3].vs_tracker.n == 0);
  const auto j = toJson(sweep);
  CHECK(j[3]["mean_cm"].is_null());
  CHECK(j[1]["accepted"] == 2);
}

TEST_CASE("the peer's inlier sweep accepts by inliers and rms, views without a fix rejected",
          "[experiment]") {
  auto trial = [](int inliers, double rms, double err_x) {
    PositionTrial t;
    t.truth = common::Pose2(1.0, 1.0, 0.0);
    common::PoseWithCovariance fix;
    fix.pose = t.truth;
    t.tracker.explorer = fix;
    features::FeatureFix f;
    f.pose = common::Pose2(1.0 + err_x, 1.0, 0.0);
    f.inliers = inliers;
    f.rms_px = rms;
    t.peer = f;
    return t;
  };
  // 8, 20 and 60 inliers (errors 30, 10, 2 cm); 90 inliers of too large an rms; one view with
  // no pose at all (0 inliers); one trial the peer did not run on (not counted).
  std::vector<PositionTrial> trials{trial(8, 1.0, 0.30), trial(20, 1.0, 0.10), trial(60, 0.8, 0.02),
                                    trial(90, 2.5, 1.0), trial(0, 0.0, 0.0)};
  trials.emplace_back();
  const auto sweep = sweepPeerInliers(trials, {0.0, 12.0, 30.0, 100.0}, 2.0);
  REQUIRE(sweep.size() == 4);
  CHECK(sweep[0].rejected == 2);
  CHECK(sweep[0].vs_tracker.mean_cm == Approx((30.0 + 10.0 + 2.0) / 3.0));
  CHECK(sweep[1].rejected == 3);
  CHECK(sweep[1].vs_tracker.mean_cm == Approx(6.0));
  CHECK(sweep[2].rejected == 4);
  CHECK(sweep[2].vs_tracker.mean_cm == Approx(2.0));
  CHECK(sweep[3].rejected == 5);
  CHECK(sweep[3].vs_tracker.n == 0);
  const std::string md = peerSweepMarkdown(sweep, 12);
  CHECK(md.find("| **12** | 3 | 2 | 6.00 cm | 10.0 cm |") != std::string::npos);
  CHECK(md.find("| 100 | 5 | 0 | – | – |") != std::string::npos);
}

TEST_CASE("a recorded session of a world given by path is found again by its file",
          "[experiment]") {
  // A user's own world: a copy of tiny under another name, outside the shipped worlds.
  const fs::path dir = fs::temp_directory_path() / "tether_test_own_world";
  fs::remove_all(dir);
  fs::create_directories(dir / "session");
  const fs::path own = dir / "my_room.yaml";
  fs::copy_file(sim::worldsDir() + "/tiny.yaml", own);
  std::ofstream(dir / "session" / "summary.json")
      << nlohmann::json{{"world", "tiny_copy_not_shipped"}, {"world_file", own.string()}}.dump();
  ExperimentSpec spec = experimentSpec(ExperimentKind::kExp2, /*quick=*/true);
  spec.world = own.string();
  MappingOptions o;
  o.session_dir = (dir / "session").string();
  o.reuse_session = true;
  // The world loads from the summary's file; what stops it is the missing captures.
  CHECK_THROWS_WITH(prepareMap(spec, o, {}), Catch::Contains("has no captures"));
}

TEST_CASE("the demo's summary says what was mapped, how well, and what to open",
          "[experiment][demo]") {
  const fs::path dir = fs::temp_directory_path() / "tether_demo_summary";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "trajectories.png") << "x";
  const nlohmann::json session = {
      {"world", "tiny"},
      {"profile", "realistic"},
      {"captures", 9},
      {"captures_planned", 10},
      {"sim_s", 120.0},
      {"capture_error",
       {{"fused_cm", {{"mean", 0.08}, {"max", 0.16}}}, {"odometry_cm", {{"mean", 3.6}}}}}};
  const nlohmann::json metrics = {{"positions", 20},
                                  {"rejected", 2},
                                  {"mean_cm", 4.3},
                                  {"truth", {{"mean_cm", 4.5}}},
                                  {"odometry_mean_cm", 30.0}};
  const std::string s =
      demoSummary(session, metrics, dir.string(), {"out/error_cdf.png", "out/results.md"});
  INFO(s);
  CHECK_THAT(s, Catch::Contains("'tiny' (sensor profile realistic): 9 images captured of 10"));
  CHECK_THAT(s, Catch::Contains("0.08 cm mean (0.16 cm max), odometry alone 3.6 cm"));
  CHECK_THAT(s, Catch::Contains("18 of 20 localized, 4.3 cm mean error"));
  CHECK_THAT(s, Catch::Contains("retrieval n/a cm"));       // a figure the run did not give
  CHECK_THAT(s, !Catch::Contains("structure-based peer"));  // the peer did not run
  CHECK_THAT(s, Catch::Contains((dir / "trajectories.png").string()));
  CHECK_THAT(s, !Catch::Contains("odometry_error.png"));  // not written: not offered
  CHECK_THAT(s, Catch::Contains("out/error_cdf.png"));
  CHECK_THAT(s, Catch::Contains("Every figure: out/results.md"));
}
