// Suite `learning`: the landmark learning stage (paper §1.5) on views the simulator renders in
// the lab world: a 21x21 grid of 320x240 images at one heading (441) and at four (1764).
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "bench/suite_registry.h"
#include "common/angle.h"
#include "landmarks/map_file.h"
#include "learning/learning_report.h"
#include "learning/map_learner.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tether::bench {
namespace {

using learning::LearnResult;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json stageSeconds(const LearnResult& r) {
  double a = 0, t = 0, m = 0;
  for (const auto& s : r.stats) {
    a += s.seconds_attention;
    t += s.seconds_tracking;
    m += s.seconds_models;
  }
  return {{"attention", a}, {"tracking", t}, {"models", m}};
}

nlohmann::json runLearning(const BenchOptions& opt) {
  const std::string world_name = opt.world.empty() ? "lab" : opt.world;
  const sim::World world = loadBenchWorld(world_name, opt);
  const sim::CameraModel& model = world.explorer_camera;
  const int n = opt.quick ? 11 : 21;
  // A 2 m x 2 m patch of free floor, 10 cm spacing (5 cm quick: same area, fewer images).
  const double x0 = 0.7, y0 = 1.0, side = 2.0;
  const double headings[4] = {0.0, common::kPi / 2, common::kPi, -common::kPi / 2};

  learning::TrainingSet set;
  std::vector<common::Pose2> poses;
  for (int h = 0; h < 4; ++h)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix)
        poses.emplace_back(x0 + side * ix / (n - 1), y0 + side * iy / (n - 1), headings[h]);
  set.images.resize(poses.size());
  const sim::RenderEffects effects{1.0, 0.0, 2.0, 0.0};  // 2 grey levels of sensor noise
  auto t0 = std::chrono::steady_clock::now();
  std::cerr << "learning: rendering " << poses.size() << " views of '" << world_name << "'\n";
#pragma omp parallel for schedule(dynamic, 8)
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) {
    std::mt19937_64 rng(opt.seed * 1000003ull + static_cast<uint64_t>(i));
    learning::TrainingImage& ti = set.images[i];
    ti.image = sim::renderCamera(world, poses[i], model, {}, effects, &rng);
    ti.pose = poses[i];
    ti.heading_id = i / (n * n);
  }
  const double seconds_render = secondsSince(t0);
  const auto cam = landmarks::CameraInfo::fromHfov(model.width, model.height, model.hfov);
  learning::LearnParams params;
  params.seed = opt.seed;
  const auto groups = learning::groupByHeading(set.images);

  t0 = std::chrono::steady_clock::now();
  const LearnResult one = learning::learnMap(set, groups, cam, params, {}, 0);
  const double seconds_one = secondsSince(t0);
  std::cerr << "learning: one heading " << seconds_one << " s, kept " << one.map.landmarkCount()
            << "\n";
  t0 = std::chrono::steady_clock::now();
  const LearnResult all = learning::learnMap(set, groups, cam, params, {});
  const double seconds_all = secondsSince(t0);
  std::cerr << "learning: four headings " << seconds_all << " s, kept " << all.map.landmarkCount()
            << "\n";
  t0 = std::chrono::steady_clock::now();
  const size_t map_bytes = landmarks::serializeMap(all.map).size();
  const double seconds_serialize = secondsSince(t0);

  const std::string a = std::to_string(n * n), b = std::to_string(4 * n * n);
  nlohmann::json out;
  out["world"] = world_name;
  out["seed"] = opt.seed;
  out["grid"] = std::to_string(n) + "x" + std::to_string(n) + " over 2 m x 2 m";
#ifdef _OPENMP
  out["threads"] = omp_get_max_threads();
#else
  out["threads"] = 1;
#endif
  out["seconds_render"] = seconds_render;
  out["seconds_" + a] = seconds_one;
  out["seconds_" + b] = seconds_all;
  out["stage_seconds_" + a] = stageSeconds(one);
  out["stage_seconds_" + b] = stageSeconds(all);
  out["landmarks_kept"] = all.map.landmarkCount();
  out["landmarks_kept_" + a] = one.map.landmarkCount();
  const double med = learning::medianCvErrorPx(all), med1 = learning::medianCvErrorPx(one);
  out["median_cv_px"] = std::isfinite(med) ? nlohmann::json(med) : nlohmann::json(nullptr);
  out["median_cv_px_" + a] = std::isfinite(med1) ? nlohmann::json(med1) : nlohmann::json(nullptr);
  const nlohmann::json summary = learning::learningSummary(all);
  out["candidates"] = summary["candidates"];
  out["tracked"] = summary["tracked"];
  nlohmann::json per = nlohmann::json::array();
  for (const auto& h : summary["headings"]) {
    per.push_back({{"heading_id", h["heading_id"]},
                   {"bootstrap_images", h["bootstrap_images"].size()},
                   {"candidates_bootstrap", h["candidates_bootstrap"]},
                   {"tracked", h["tracked"]},
                   {"kept", h["kept"]},
                   {"min_coverage", h["min_coverage"]}});
  }
  out["per_heading"] = per;
  out["map_bytes"] = map_bytes;
  out["seconds_serialize"] = seconds_serialize;
  return out;
}

const bool registered = registerSuite(
    "learning",
    "landmark learning on rendered lab views: seconds for 441 and 1764 images, kept, median LOO px",
    runLearning);

}  // namespace
}  // namespace tether::bench
