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
#include "experiments/experiment_peer.h"
#include "experiments/experiment_plots.h"
#include "experiments/experiment_positions.h"
#include "experiments/experiment_report.h"
#include "experiments/experiment_retrieval.h"
#include "experiments/experiment_threshold_sweep.h"
#include "experiments/experiment_walk.h"
#include "localization/map_localizer.h"
#include "planner/world_floor_map.h"

namespace tether::experiments {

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

// The viewing direction evaluated must be one the map knows (a single-heading session's map
// has only the directions of travel): else it is dropped with a warning.
void dropUnknownHeading(const landmarks::LandmarkMap& map, ExperimentSpec* spec,
                        ReportContext* ctx) {
  if (!spec->evaluated_heading) return;
  bool known = false;
  for (const auto& h : map.headings) {
    known = known || (h.landmarks.size() >= 5 &&
                      std::abs(common::angleDiff(h.reference_theta, *spec->evaluated_heading)) <
                          common::deg2rad(20.0));
  }
  if (known) return;
  ctx->warnings.push_back(
      "the map has no viewing direction near " +
      std::to_string(static_cast<int>(std::lround(common::rad2deg(*spec->evaluated_heading)))) +
      "°: each position uses a direction of the map drawn at random");
  spec->evaluated_heading.reset();
}

// Where test positions may lie: near the training positions, on the floor, off the stations.
TestArea testAreaOf(const MappedEnvironment& env, const planner::FloorMap& floor,
                    const ExperimentSpec& spec) {
  TestArea area;
  area.floor = &floor;
  area.training_positions = env.training_positions;
  area.max_distance = spec.spacing;
  for (const auto& room : env.world.rooms) area.stations.push_back(room.base_station.translation());
  return area;
}

// What results.json says of the experiment itself: its set-up, inputs and the map.
nlohmann::json experimentHeader(const ExperimentSpec& spec, const MappedEnvironment& env,
                                const std::string& session_dir, const std::string& map_file) {
  nlohmann::json r;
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
  return r;
}

// The pictures of one experiment: written into the results directory, named in the report and
// in the outcome's files.
class Figures {
 public:
  Figures(const fs::path& out, ReportContext* ctx, ExperimentOutcome* o)
      : out_(out), ctx_(ctx), o_(o) {}
  std::string path(const std::string& name) const { return (out_ / name).string(); }
  void image(const std::string& name, const cv::Mat& img) {
    cv::imwrite(path(name), img);
    listed(name);
  }
  // A chart a plotting call drew (ok) or failed to draw (err).
  void chart(const std::string& name, bool ok, const std::string& err) {
    if (ok) {
      listed(name);
    } else {
      ctx_->warnings.push_back("chart " + name + " not drawn: " + err);
    }
  }

 private:
  void listed(const std::string& name) {
    ctx_->figures.push_back(name);
    o_->files.push_back(path(name));
  }
  fs::path out_;
  ReportContext* ctx_;
  ExperimentOutcome* o_;
};

using Say = std::function<void(const std::string&)>;

// The structure-based peer's feature map, from the images tether learned from (undistorted
// with the map's calibration, if any).
PeerMap buildPeer(const MappedEnvironment& env, const fs::path& out, const Say& say) {
  say("building the structure-based peer's feature map");
  learning::TrainingSet peer_set = env.training;
  if (env.map.calibration) learning::undistortTrainingSet(peer_set, *env.map.calibration);
  PeerMap peer = buildPeerMap(peer_set, peer_set.camera, (out / "features.tfm").string());
  say("  " + std::to_string(peer.map.points.size()) + " points in " + std::to_string(peer.build_s) +
      " s, " + std::to_string(peer.map_mb) + " MB");
  return peer;
}

// The walk experiment: the walk (the peer beside tether when asked), its figures, metrics,
// results and report.
void evaluateWalk(const localization::MapLocalizer& localizer,
                  const NearestImageRetrieval& retrieval, const MappedEnvironment& env,
                  const TestArea& area, const ExperimentSpec& spec, const fs::path& out,
                  const Say& say, ReportContext* ctx, Figures* figures, ExperimentOutcome* o) {
  std::optional<PeerMap> peer;
  std::optional<features::FeatureLocalizer> peer_localizer;
  if (spec.peer) {
    peer = buildPeer(env, out, say);
    peer_localizer.emplace(peer->map);
  }
  say("random walk: " + std::to_string(spec.walk_steps) + " steps");
  const WalkResult walk = runRandomWalk(
      localizer, &retrieval, peer_localizer ? &*peer_localizer : nullptr, env.world, area, spec,
      [&](int d, int n) { say("  step " + std::to_string(d) + "/" + std::to_string(n)); });
  const WalkEnd end = walkEnd(walk);
  figures->image("fig_1_12b_walk.png",
                 drawWalkFigure(env.world, walk, "Fig. 1.12b: random walk, " + env.world.name));
  std::string err;
  const bool ok = plotWalkErrors(walk, figures->path("walk_errors.png"), &err);
  figures->chart("walk_errors.png", ok, err);
  nlohmann::json& r = o->results;
  o->metrics = walkMetrics(end, tetherTally(walk), peerTally(walk));
  if (peer) {
    o->metrics["features_map_build_s"] = peer->build_s;
    o->metrics["features_map_mb"] = peer->map_mb;
    o->metrics["features_map_points"] = peer->map.points.size();
  }
  r["walk"] = walkJson(walk);
  r["end"] = toJson(end);
  r["metrics"] = o->metrics;
  o->markdown = walkMarkdown(spec, *ctx, walk, end);
}

// The median one-view localization time of the trials, ms (0 without trials).
double medianMsPerImage(const std::vector<PositionTrial>& trials) {
  std::vector<double> ms;
  for (const auto& t : trials) ms.push_back(1000.0 * t.seconds_vision);
  if (ms.empty()) return 0.0;
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

// The figures of exp1/exp2 (positions, coverage, error CDF) and the acceptance threshold's
// sweep with its chart.
std::vector<ThresholdPoint> drawPositionFigures(const MappedEnvironment& env,
                                                const localization::MapLocalizer& localizer,
                                                const ExperimentSpec& spec,
                                                const std::vector<PositionTrial>& trials,
                                                Figures* figures) {
  const std::string fig =
      spec.kind == ExperimentKind::kExp1 ? "fig_1_9b_positions.png" : "fig_1_12a_positions.png";
  const std::string fig_title = spec.kind == ExperimentKind::kExp1
                                    ? "Fig. 1.9b: tracker (o) vs vision (x), "
                                    : "Fig. 1.12a: tracker (o) vs vision (x), ";
  figures->image(fig, drawPositionsFigure(env.world, trials,
                                          fig_title + std::to_string(trials.size()) + " positions",
                                          spec.four_views));
  figures->image("map_coverage.png", drawMapCoverage(env.world, localizer));
  std::string err;
  const bool ok = plotPositionErrorCdf(trials, figures->path("error_cdf.png"), &err);
  figures->chart("error_cdf.png", ok, err);
  std::vector<double> thresholds;
  for (int k = 0; k <= 40; ++k) thresholds.push_back(k);
  const auto sweep = sweepRatioThreshold(trials, thresholds);
  const PaperFigure* paper_rej = paperFigure(spec, "rejected");
  const PaperFigure* paper_mean = paperFigure(spec, "mean_cm");
  const bool ok_sweep = plotThresholdSweep(
      sweep, paper_rej && paper_mean ? static_cast<int>(paper_rej->value) : -1,
      paper_mean ? paper_mean->value : 0.0, figures->path("threshold_sweep.png"), &err);
  figures->chart("threshold_sweep.png", ok_sweep, err);
  return sweep;
}

// exp1 / exp2: localization at random positions (and the peer beside it when asked), figures,
// metrics, results and report.
void evaluatePositions(const localization::MapLocalizer& localizer,
                       const NearestImageRetrieval& retrieval, const MappedEnvironment& env,
                       const TestArea& area, const ExperimentSpec& spec, const fs::path& out,
                       const std::string& map_file, const Say& say, ReportContext* ctx,
                       Figures* figures, ExperimentOutcome* o) {
  say("localizing at " + std::to_string(spec.positions) + " random positions");
  int last = -1;
  ExperimentObserver observer(env.world, spec.seed);
  std::optional<PeerMap> peer;
  std::optional<features::FeatureLocalizer> peer_localizer;
  if (spec.peer) {
    peer = buildPeer(env, out, say);
    peer_localizer.emplace(peer->map);
  }
  const auto trials =
      runPositionTrials(localizer, &retrieval, peer_localizer ? &*peer_localizer : nullptr,
                        observer, area, spec, [&](int d, int n) {
                          const int pct = 100 * d / n;
                          if (pct / 10 != last / 10 || d == n) {
                            say("  " + std::to_string(d) + "/" + std::to_string(n) + " positions");
                            last = pct;
                          }
                        });
  const PositionSummary summary = summarizeTrials(trials);
  if (!trials.empty()) ctx->median_ms_per_image = medianMsPerImage(trials);
  const auto sweep = drawPositionFigures(env, localizer, spec, trials, figures);
  nlohmann::json& r = o->results;
  o->metrics = positionsMetrics(spec, summary);
  r["threshold_sweep"] = toJson(sweep);
  r["summary"] = toJson(summary);
  r["trials"] = trialsJson(trials);
  r["metrics"] = o->metrics;
  r["median_ms_per_image"] = ctx->median_ms_per_image;
  o->markdown = positionsMarkdown(spec, *ctx, summary, sweep,
                                  localizer.params().acceptance.min_log_likelihood_ratio);
  if (peer) {
    std::error_code ec;
    const auto bytes = fs::file_size(map_file, ec);
    const nlohmann::json pm =
        peerMetrics(trials, *peer, ec ? 0.0 : bytes / 1e6, env.seconds_learning);
    o->markdown += peerMarkdown(o->metrics, pm);
    const features::FeatureLocalizerParams& lp = peer_localizer->params();
    const auto peer_sweep =
        sweepPeerInliers(trials, {6, 8, 10, 12, 15, 20, 25, 30, 40, 50, 70, 100}, lp.max_rms_px);
    o->markdown += peerSweepMarkdown(peer_sweep, lp.min_inliers);
    r["features_threshold_sweep"] = toJson(peer_sweep);
    o->metrics.update(pm);
    r["metrics"] = o->metrics;
  }
}

}  // namespace

ExperimentOutcome evaluateExperiment(const ExperimentSpec& spec_in, const MappedEnvironment& env,
                                     const std::string& out_dir, const std::string& session_dir,
                                     const std::string& map_file,
                                     const std::function<void(const std::string&)>& log) {
  const Say say = [&](const std::string& s) {
    if (log) log(s);
  };
  ExperimentSpec spec = spec_in;
  const fs::path out(out_dir);
  fs::create_directories(out);
  ReportContext ctx = contextFor(env, session_dir, map_file);
  dropUnknownHeading(env.map, &spec, &ctx);
  say("preparing the localizer (" + std::to_string(env.map.landmarkCount()) + " landmarks)");
  const localization::MapLocalizer localizer(env.map, spec.localizer);
  const NearestImageRetrieval retrieval(env.training);
  const planner::FloorMap floor = planner::floorMapFromWorld(env.world);
  const TestArea area = testAreaOf(env, floor, spec);

  ExperimentOutcome o;
  o.results = experimentHeader(spec, env, session_dir, map_file);
  Figures figures(out, &ctx, &o);
  if (spec.kind == ExperimentKind::kWalk) {
    evaluateWalk(localizer, retrieval, env, area, spec, out, say, &ctx, &figures, &o);
  } else {
    evaluatePositions(localizer, retrieval, env, area, spec, out, map_file, say, &ctx, &figures,
                      &o);
  }
  nlohmann::json& r = o.results;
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

}  // namespace tether::experiments
