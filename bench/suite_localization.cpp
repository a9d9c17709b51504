// Suite `localization`: cost and accuracy of single-image pose estimation (issue 8) on rendered
// images of the simulator's `lab`. A map is learned from a grid of poses 25 cm apart (the
// paper's Experiment 2 spacing) over [1, 4] x [1, 4] m, four headings, free space only (quick:
// [1.5, 3.5]^2); test images at random free poses inside it, with sensor noise. For the cost by
// landmark count the map's landmarks are taken from the heading groups in turn; only counts
// above the map's (flagged in the output) replicate landmarks.
// ms are CPU time of the calling thread (OpenCV and Eigen set to one thread), so a loaded
// machine does not inflate them; wall time is reported beside.
// Arguments: `realistic` takes every image with the realistic camera (sim/camera_errors.h),
// calibrated first from simulated chessboard images as a user would (tether-calibrate-camera's
// library) and undistorted before learning and localization; `uncalibrated` skips that
// calibration; `without=SOURCE` (repeatable) turns one camera error source off.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <opencv2/core.hpp>
#include <random>

#include "bench/localization_peer.h"
#include "bench/suite_registry.h"
#include "calibration/chessboard_calibration.h"
#include "common/angle.h"
#include "learning/map_learner.h"
#include "learning/training_set.h"
#include "localization/map_localizer.h"
#include "sim/camera_errors.h"
#include "sim/camera_renderer.h"
#include "sim/chessboard_views.h"
#include "sim/world.h"

namespace tether::bench {
namespace {

double threadMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

landmarks::CameraInfo cameraInfo(const sim::CameraModel& m) {
  // The simulator's camera is a centred pinhole with square pixels.
  return landmarks::CameraInfo::fromHfov(m.width, m.height, m.hfov);
}

cv::Mat render(const sim::World& w, const common::Pose2& p, std::mt19937_64* rng) {
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  return sim::renderCamera(w, p, w.explorer_camera, {}, fx, rng);
}

// `n` landmarks taken from the heading groups in turn; once a group is used up its landmarks
// are repeated with new ids.
landmarks::LandmarkMap subsetMap(const landmarks::LandmarkMap& full, int n) {
  landmarks::LandmarkMap m = full;
  for (auto& h : m.headings) h.landmarks.clear();
  std::vector<size_t> next(full.headings.size(), 0);
  int taken = 0;
  while (taken < n) {
    for (size_t g = 0; g < full.headings.size() && taken < n; ++g) {
      const auto& src = full.headings[g].landmarks;
      if (src.empty()) continue;
      landmarks::LandmarkModel lm = src[next[g] % src.size()];
      lm.id = static_cast<int>(100000 + next[g]++);
      m.headings[g].landmarks.push_back(lm);
      ++taken;
    }
  }
  return m;
}

// The camera the suite's arguments ask for (see the file comment), applied to the world.
nlohmann::json setUpCamera(const BenchOptions& opt, sim::World* world, bool* calibrate) {
  *calibrate = true;
  nlohmann::json off = nlohmann::json::array();
  for (const std::string& a : opt.args) {
    if (a == "uncalibrated") {
      *calibrate = false;
    } else if (a.rfind("without=", 0) == 0) {
      off.push_back(a.substr(8));
    } else {
      throw std::invalid_argument("localization: unknown argument '" + a +
                                  "' (uncalibrated, without=SOURCE)");
    }
  }
  // The profile (--profile) has set the camera's error sources; arguments switch some off.
  for (const auto& name : off) {
    sim::turnOff(world->explorer_camera.errors, sim::cameraErrorSourceFromName(name));
  }
  *calibrate = *calibrate && world->explorer_camera.errors.any();
  return {{"without", off}, {"calibrated", *calibrate}};
}

// Calibrates the explorer camera from 25 simulated chessboard images at its start, as a user
// would before mapping; the estimate's figures go into `report`.
common::CameraCalibration calibrateExplorerCamera(const sim::World& world, unsigned seed,
                                                  nlohmann::json* report) {
  const sim::Chessboard board;
  const auto placements =
      sim::chessboardPlacements(world.explorer_start, world.explorer_camera, board, 25, seed);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  std::mt19937_64 rng(seed + 1);
  const auto images = sim::renderChessboardViews(world, world.explorer_start, world.explorer_camera,
                                                 board, placements, fx, &rng);
  const auto rep = calibration::calibrateCamera(images, {}, {});
  const common::CameraCalibration truth = sim::trueCalibration(world.explorer_camera);
  const auto seen = calibration::observedCorners(rep);
  (*report)["calibration"] = {
      {"views", rep.used},
      {"rms_px", rep.calibration.rms_px},
      {"max_ray_error_px", calibration::maxRayDifferencePx(rep.calibration, truth, seen)},
      {"max_lens_error_px", calibration::maxLensDifferencePx(rep.calibration, truth, seen)},
      {"fx_error_px", rep.calibration.intrinsics.fx - truth.intrinsics.fx},
      {"cx_error_px", rep.calibration.intrinsics.cx - truth.intrinsics.cx},
      {"cy_error_px", rep.calibration.intrinsics.cy - truth.intrinsics.cy}};
  return rep.calibration;
}

// The square the map is learned over and tested in, and the training grid's spacing.
struct BenchArea {
  double x0 = 1.0, x1 = 4.0, y0 = 1.0, y1 = 4.0;
  double spacing = 0.25, clearance = 0.35;  // m
  bool free(const sim::World& world, double x, double y) const {
    const Eigen::Vector2d p(x, y);
    return world.clearance(p) >= clearance && !world.insideBox(p);
  }
};

// Training images on the area's grid, four headings (each with a small error), free poses only.
learning::TrainingSet renderTrainingGrid(const sim::World& world, const BenchArea& a,
                                         const landmarks::CameraInfo& cam, std::mt19937_64* rng) {
  learning::TrainingSet set;
  set.camera = cam;
  std::uniform_real_distribution<double> jitter(-common::deg2rad(0.5), common::deg2rad(0.5));
  const int n = static_cast<int>(std::lround((a.x1 - a.x0) / a.spacing)) + 1;
  for (int h = 0; h < 4; ++h)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const double x = a.x0 + a.spacing * ix, y = a.y0 + a.spacing * iy;
        if (!a.free(world, x, y)) continue;
        learning::TrainingImage ti;
        ti.pose = common::Pose2(x, y, h * common::kPi / 2 + jitter(*rng));
        ti.image = render(world, ti.pose, rng);
        ti.heading_id = h;
        set.images.push_back(ti);
      }
  return set;
}

// One test position: four images (headings 0, 90, 180, 270 deg from north + a small error).
struct TestPosition {
  common::Pose2 truth;         // of view 0 (heading 90 deg, north)
  std::vector<cv::Mat> views;  // north, west, south, east
};

std::vector<TestPosition> renderTestPositions(const sim::World& world, const BenchArea& a,
                                              int positions, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> ux(a.x0 + 0.1, a.x1 - 0.1), uy(a.y0 + 0.1, a.y1 - 0.1),
      ut(-0.04, 0.04);
  std::vector<TestPosition> tests;
  for (int k = 0; k < positions; ++k) {
    TestPosition t;
    double x = ux(*rng), y = uy(*rng);
    while (!a.free(world, x, y)) x = ux(*rng), y = uy(*rng);
    const double th = common::kPi / 2 + ut(*rng);
    t.truth = common::Pose2(x, y, th);
    for (int v = 0; v < 4; ++v)
      t.views.push_back(render(world, common::Pose2(x, y, th + v * common::kPi / 2), rng));
    tests.push_back(t);
  }
  return tests;
}

// Cost against the number of landmarks (no heading hint: every group is searched), into `out`.
// Each image is localized `reps` times and its fastest run counts (CPU time of this thread):
// the cost of the computation, not of whatever else the machine ran meanwhile;
// wall_ms_per_image is the mean over every run.
void timeByLandmarkCount(const landmarks::LandmarkMap& full, const std::vector<TestPosition>& tests,
                         int reps, nlohmann::json* out) {
  nlohmann::json by = nlohmann::json::object();
  double ms200 = 0.0, wall200 = 0.0, hinted200 = 0.0;
  for (int count : {25, 50, 100, 200}) {
    const localization::MapLocalizer loc(subsetMap(full, count));
    double cpu = 0.0, wall = 0.0, hinted = 0.0;
    for (const TestPosition& t : tests) {
      double fastest = std::numeric_limits<double>::infinity(), fastest_hinted = fastest;
      for (int r = 0; r < reps; ++r) {
        const double c0 = threadMs();
        const auto w0 = std::chrono::steady_clock::now();
        loc.localize(t.views[0]);
        fastest = std::min(fastest, threadMs() - c0);
        wall += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0)
                    .count();
        // With a heading hint (as the experiments): one group searched.
        localization::LocalizeOptions o;
        o.heading_hint = common::kPi / 2;
        const double h0 = threadMs();
        loc.localize(t.views[0], o);
        fastest_hinted = std::min(fastest_hinted, threadMs() - h0);
      }
      cpu += fastest;
      hinted += fastest_hinted;
    }
    by[std::to_string(count)] = cpu / tests.size();
    if (count == 200) {
      ms200 = cpu / tests.size();
      wall200 = wall / (tests.size() * reps);
      hinted200 = hinted / tests.size();
    }
    std::cerr << "localization: " << count << " landmarks: " << cpu / tests.size() << " ms ("
              << hinted / tests.size() << " ms with a heading hint)\n";
  }
  (*out)["timing_repetitions"] = reps;
  (*out)["ms_by_landmarks"] = by;
  (*out)["ms_per_image"] = ms200;
  (*out)["wall_ms_per_image"] = wall200;
  (*out)["ms_per_image_heading_hint"] = hinted200;
  (*out)["landmarks_replicated_above"] = full.landmarkCount();
}

// Accuracy with the whole map: the north view alone (no hint), or the four views fused.
nlohmann::json accuracy(const localization::MapLocalizer& loc,
                        const std::vector<TestPosition>& tests, bool four) {
  double sum = 0.0, sx = 0.0, sy = 0.0, mx = 0.0, mn = 1e9, cpu = 0.0;
  int accepted = 0, rejected = 0;
  for (const TestPosition& t : tests) {
    const double c0 = threadMs();
    localization::LocalizationResult r;
    if (four) {
      std::vector<localization::LocalizationView> v;
      for (int k = 0; k < 4; ++k) v.push_back({t.views[k], k * common::kPi / 2});
      r = loc.localizeViews(v);
    } else {
      r = loc.localize(t.views[0]);
    }
    cpu += threadMs() - c0;
    if (!r.accepted) {
      std::cerr << "localization: " << (four ? "four-view" : "single") << " rejected: " << r.reason
                << " (matched " << r.landmarks_matched << ", inliers " << r.inliers << ")\n";
      ++rejected;
      continue;
    }
    ++accepted;
    const double ex = std::abs(r.pose.x - t.truth.x), ey = std::abs(r.pose.y - t.truth.y);
    const double e = std::hypot(ex, ey);
    sum += e;
    sx += ex;
    sy += ey;
    mx = std::max(mx, e);
    mn = std::min(mn, e);
  }
  nlohmann::json j;
  j["images"] = tests.size();
  j["rejected"] = rejected;
  j["mean_cm"] = accepted ? 100 * sum / accepted : -1.0;
  j["mean_x_cm"] = accepted ? 100 * sx / accepted : -1.0;
  j["mean_y_cm"] = accepted ? 100 * sy / accepted : -1.0;
  j["max_cm"] = accepted ? 100 * mx : -1.0;
  j["min_cm"] = accepted ? 100 * mn : -1.0;
  j["ms_per_fix"] = cpu / tests.size();
  return j;
}

nlohmann::json runLocalization(const BenchOptions& opt) {
  sim::World world = loadBenchWorld(opt.world.empty() ? "lab" : opt.world, opt);
  bool calibrate = false;
  nlohmann::json camera_report = setUpCamera(opt, &world, &calibrate);
  landmarks::CameraInfo cam = cameraInfo(world.explorer_camera);
  std::mt19937_64 rng(opt.seed);
  BenchArea area;
  area.x0 = area.y0 = opt.quick ? 1.5 : 1.0;
  area.x1 = area.y1 = opt.quick ? 3.5 : 4.0;
  learning::TrainingSet set = renderTrainingGrid(world, area, cam, &rng);
  if (calibrate) {
    learning::undistortTrainingSet(set, calibrateExplorerCamera(world, opt.seed, &camera_report));
    cam = set.camera;
  }
  learning::LearnParams lp;
  lp.seed = opt.seed;

  std::cerr << "localization: learning a map from " << set.images.size() << " images\n";
  const auto t_learn = std::chrono::steady_clock::now();
  const landmarks::LandmarkMap full =
      learning::learnMap(set, learning::groupByHeading(set.images), cam, lp).map;
  const double learn_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_learn).count();
  const std::vector<TestPosition> tests =
      renderTestPositions(world, area, opt.quick ? 8 : 30, &rng);

  const int eigen_threads = Eigen::nbThreads();
  const int cv_threads = cv::getNumThreads();
  Eigen::setNbThreads(1);
  cv::setNumThreads(1);

  nlohmann::json out;
  out["seed"] = opt.seed;
  out["world"] = world.name;
  out["camera"] = camera_report;
  out["map"] = {{"landmarks", full.landmarkCount()},
                {"training_images", set.images.size()},
                {"learn_seconds", learn_s}};
  nlohmann::json per_heading = nlohmann::json::array();
  for (const auto& h : full.headings) per_heading.push_back(h.landmarks.size());
  out["map"]["landmarks_per_heading"] = per_heading;
  timeByLandmarkCount(full, tests, opt.quick ? 1 : 3, &out);

  const localization::MapLocalizer loc(full);
  out["single_view"] = accuracy(loc, tests, false);
  out["four_view"] = accuracy(loc, tests, true);
  const double m1 = out["single_view"]["mean_cm"], m4 = out["four_view"]["mean_cm"];
  out["four_view_gain"] = {{"mean_cm_reduction", m1 > 0 && m4 > 0 ? m1 - m4 : 0.0},
                           {"rejected_reduction", out["single_view"]["rejected"].get<int>() -
                                                      out["four_view"]["rejected"].get<int>()}};

  // The structure-based peer on the same training images and north views (features/).
  std::vector<PeerTestView> north;
  for (const TestPosition& t : tests) north.push_back({t.truth, t.views[0]});
  out["features"] = peerLocalization(set, cam, north, threadMs);
  out["features_ms_per_image"] = out["features"]["ms_per_image"];
  out["features_map_build_s"] = out["features"]["map_build_s"];
  out["features_map_mb"] = out["features"]["map_mb"];

  Eigen::setNbThreads(eigen_threads);
  cv::setNumThreads(cv_threads);
  return out;
}

const bool registered = registerSuite(
    "localization",
    "single-image pose estimation: ms per image by landmark count, accuracy, four-view gain",
    runLocalization);

}  // namespace
}  // namespace tether::bench
