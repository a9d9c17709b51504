#include "experiments/experiment_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

#include "common/angle.h"
#include "localization/map_localizer.h"
#include "planner/world_floor_map.h"
#include "experiments/experiment_peer.h"
#include "experiments/experiment_plots.h"
#include "experiments/experiment_positions.h"
#include "experiments/experiment_report.h"
#include "experiments/experiment_retrieval.h"
#include "experiments/experiment_threshold_sweep.h"
#include "experiments/experiment_walk.h"

namespace tether::session {

namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write '" + tmp.string() + "'");
    out << text;
    if (!out) throw std::runtime_error("error writing '" + tmp.string() + "'");
  }
  fs::rename(tmp, file);
}

ReportContext contextFor(const MappedEnvironment& env, const std::string& session_dir,
                         const std::string& map_file) {
  ReportContext c;
  c.world = env.world.name;
  c.session_dir = session_dir;
  c.map_file = map_file;
  c.training_images = static_cast<int>(env.training.images.size());
  c.landmarks = env.map.landmarkCount();
  if (env.map.calibration) c.calibration = env.map.calibration->source;
  for (const auto& h : env.map.headings) {
    c.landmarks_by_heading.push_back({h.reference_theta, static_cast<int>(h.landmarks.size())});
  }
  if (env.session_summary.is_object()) {
    c.session_stopped = env.session_summary.value("stopped_because", std::string());
  }
  c.warnings = env.warnings;
  return c;
}

}  // namespace

ExperimentOutcome evaluateExperiment(const ExperimentSpec& spec_in, const MappedEnvironment& env,
                                     const std::string& out_dir, const std::string& session_dir,
                                     const std::string& map_file,
                                     const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& s) {
    if (log) log(s);
  };
  ExperimentSpec spec = spec_in;
  const fs::path out(out_dir);
  fs::create_directories(out);
  ReportContext ctx = contextFor(env, session_dir, map_file);

  // The viewing direction evaluated must be one the map knows (a single-heading session's map
  // has only the directions of travel).
  if (spec.evaluated_heading) {
    bool known = false;
    for (const auto& h : env.map.headings) {
      known = known || (h.landmarks.size() >= 5 &&
                        std::abs(common::angleDiff(h.reference_theta, *spec.evaluated_heading)) <
                            common::deg2rad(20.0));
    }
    if (!known) {
      ctx.warnings.push_back(
          "the map has no viewing direction near " +
          std::to_string(static_cast<int>(std::lround(common::rad2deg(*spec.evaluated_heading)))) +
          "°: each position uses a direction of the map drawn at random");
      spec.evaluated_heading.reset();
    }
  }
  say("preparing the localizer (" + std::to_string(env.map.landmarkCount()) + " landmarks)");
  const landmarks::MapLocalizer localizer(env.map, spec.localizer);
  const NearestImageRetrieval retrieval(env.training);
  const planner::FloorMap floor = planner::floorMapFromWorld(env.world);
  TestArea area;
  area.floor = &floor;
  area.training_positions = env.training_positions;
  area.max_distance = spec.spacing;
  for (const auto& room : env.world.rooms) area.stations.push_back(room.base_station.translation());

  ExperimentOutcome o;
  nlohmann::json& r = o.results;
  r["experiment"] = experimentName(spec.kind);
  r["title"] = spec.title;
  r["world"] = env.world.name;
  r["spacing_m"] = spec.spacing;
  r["headings"] = spec.headings;
  r["seed"] = spec.seed;
  r["profile"] = sim::sensorProfileName(spec.profile);
  r["sensors_off"] = spec.sensors_off;
  r["scene"] = spec.scene;
  r["quick"] = spec.quick;
  r["session_dir"] = session_dir;
  r["map_file"] = map_file;
  // The lens the map was learned with (and the localizer undistorts with): the map's own.
  r["calibrated"] = env.map.calibration.has_value();
  if (!env.calibration_file.empty()) r["calibration_file"] = env.calibration_file;
  if (!spec.localizer_params_file.empty()) r["localizer_params_file"] = spec.localizer_params_file;
  r["training_images"] = env.training.images.size();
  r["landmarks"] = env.map.landmarkCount();
  r["seconds_session"] = env.seconds_session;
  r["seconds_learning"] = env.seconds_learning;
  if (!env.learning.is_null()) r["learning"] = env.learning;
  if (!env.session_summary.is_null()) {
    r["session"] = {{"stopped_because", env.session_summary.value("stopped_because", "")},
                    {"captures", env.session_summary.value("captures", 0)}};
  }
  nlohmann::json paper = nlohmann::json::object();
  for (const auto& f : spec.paper) paper[f.key] = f.value;
  r["paper"] = paper;

  auto figure = [&](const std::string& name, const cv::Mat& img) {
    cv::imwrite((out / name).string(), img);
    ctx.figures.push_back(name);
    o.files.push_back((out / name).string());
  };
  auto chart = [&](const std::string& name, bool ok, const std::string& err) {
    if (ok) {
      ctx.figures.push_back(name);
      o.files.push_back((out / name).string());
    } else {
      ctx.warnings.push_back("chart " + name + " not drawn: " + err);
    }
  };

  if (spec.kind == ExperimentKind::kWalk) {
    say("random walk: " + std::to_string(spec.walk_steps) + " steps");
    const WalkResult walk = runRandomWalk(
        localizer, &retrieval, env.world, area, spec,
        [&](int d, int n) { say("  step " + std::to_string(d) + "/" + std::to_string(n)); });
    const WalkEnd end = walkEnd(walk);
    figure("fig_1_12b_walk.png",
           drawWalkFigure(env.world, walk, "Fig. 1.12b: random walk, " + env.world.name));
    std::string err;
    const bool ok = plotWalkErrors(walk, (out / "walk_errors.png").string(), &err);
    chart("walk_errors.png", ok, err);
    o.metrics = walkMetrics(end);
    r["walk"] = walkJson(walk);
    r["end"] = toJson(end);
    r["metrics"] = o.metrics;
    o.markdown = walkMarkdown(spec, ctx, walk, end);
  } else {
    say("localizing at " + std::to_string(spec.positions) + " random positions");
    int last = -1;
    ExperimentObserver observer(env.world, spec.seed);
    std::optional<PeerMap> peer;
    std::optional<features::FeatureLocalizer> peer_localizer;
    if (spec.peer) {
      say("building the structure-based peer's feature map");
      // From the images tether learned from: undistorted with the map's calibration, if any.
      landmarks::TrainingSet peer_set = env.training;
      if (env.map.calibration) landmarks::undistortTrainingSet(peer_set, *env.map.calibration);
      peer = buildPeerMap(peer_set, peer_set.camera, (out / "features.tfm").string());
      say("  " + std::to_string(peer->map.points.size()) + " points in " +
          std::to_string(peer->build_s) + " s, " + std::to_string(peer->map_mb) + " MB");
      peer_localizer.emplace(peer->map);
    }
    const auto trials = runPositionTrials(
        localizer, &retrieval, peer_localizer ? &*peer_localizer : nullptr, observer, area, spec,
        [&](int d, int n) {
          const int pct = 100 * d / n;
          if (pct / 10 != last / 10 || d == n) {
            say("  " + std::to_string(d) + "/" + std::to_string(n) + " positions");
            last = pct;
          }
        });
    const PositionSummary summary = summarizeTrials(trials);
    std::vector<double> ms;
    for (const auto& t : trials) ms.push_back(1000.0 * t.seconds_vision);
    if (!ms.empty()) {
      std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
      ctx.median_ms_per_image = ms[ms.size() / 2];
    }
    const std::string fig =
        spec.kind == ExperimentKind::kExp1 ? "fig_1_9b_positions.png" : "fig_1_12a_positions.png";
    const std::string fig_title = spec.kind == ExperimentKind::kExp1
                                      ? "Fig. 1.9b: tracker (o) vs vision (x), "
                                      : "Fig. 1.12a: tracker (o) vs vision (x), ";
    figure(fig, drawPositionsFigure(env.world, trials,
                                    fig_title + std::to_string(trials.size()) + " positions",
                                    spec.four_views));
    figure("map_coverage.png", drawMapCoverage(env.world, localizer));
    std::string err;
    const bool ok = plotPositionErrorCdf(trials, (out / "error_cdf.png").string(), &err);
    chart("error_cdf.png", ok, err);
    std::vector<double> thresholds;
    for (int k = 0; k <= 40; ++k) thresholds.push_back(k);
    const auto sweep = sweepRatioThreshold(trials, thresholds);
    const PaperFigure* paper_rej = paperFigure(spec, "rejected");
    const PaperFigure* paper_mean = paperFigure(spec, "mean_cm");
    const bool ok_sweep = plotThresholdSweep(
        sweep, paper_rej && paper_mean ? static_cast<int>(paper_rej->value) : -1,
        paper_mean ? paper_mean->value : 0.0, (out / "threshold_sweep.png").string(), &err);
    chart("threshold_sweep.png", ok_sweep, err);
    o.metrics = positionsMetrics(spec, summary);
    r["threshold_sweep"] = toJson(sweep);
    r["summary"] = toJson(summary);
    r["trials"] = trialsJson(trials);
    r["metrics"] = o.metrics;
    r["median_ms_per_image"] = ctx.median_ms_per_image;
    o.markdown = positionsMarkdown(spec, ctx, summary, sweep,
                                   localizer.params().min_log_likelihood_ratio);
    if (peer) {
      std::error_code ec;
      const auto bytes = fs::file_size(map_file, ec);
      const nlohmann::json pm =
          peerMetrics(trials, *peer, ec ? 0.0 : bytes / 1e6, env.seconds_learning);
      o.markdown += peerMarkdown(o.metrics, pm);
      o.metrics.update(pm);
      r["metrics"] = o.metrics;
    }
  }
  r["warnings"] = ctx.warnings;
  writeText(out / "results.md", o.markdown);
  writeText(out / "results.json", r.dump(1) + "\n");
  o.files.push_back((out / "results.md").string());
  o.files.push_back((out / "results.json").string());
  return o;
}

ExperimentOutcome runExperiment(const ExperimentOptions& options) {
  const fs::path out(options.out_dir);
  fs::create_directories(out);
  MappingOptions m;
  m.bin_dir = options.bin_dir;
  m.learn_params_file = options.learn_params_file;
  m.reuse_session = !options.session_dir.empty();
  m.session_dir = m.reuse_session ? options.session_dir : (out / "session").string();
  m.reuse_map = !options.map_file.empty();
  m.map_file = m.reuse_map ? options.map_file : (out / "map.tlm").string();
  if (!m.reuse_session && fs::exists(fs::path(m.session_dir) / "captures" / "index.csv")) {
    throw std::runtime_error("'" + m.session_dir +
                             "' already holds a session: pass --session to reuse it, or remove "
                             "it to map again");
  }
  const MappedEnvironment env = prepareMap(options.spec, m, options.log);
  return evaluateExperiment(options.spec, env, options.out_dir, m.session_dir, m.map_file,
                            options.log);
}

}  // namespace tether::session
