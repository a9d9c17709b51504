// tether-experiment: the paper's experiments (§1.6) in the simulator, each from a mapping
// session to a table: exp1 (two rooms, 40 cm, 21 random positions), exp2 (lab, 25 cm, four
// headings, 93 random positions) and walk (7 random steps in the exp2 map). Writes
// OUT/results.md (our numbers beside the paper's), OUT/results.json and the figures.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "experiments/demo_summary.h"
#include "experiments/experiment_runner.h"
#include "experiments/experiment_spec.h"
#include "localization/localizer_params_reader.h"

int main(int argc, char** argv) {
  using namespace tether::experiments;
  CLI::App app{
      "tether-experiment: reproduce the paper's experiments (sec. 1.6) in the simulator: a "
      "two-robot mapping session (tether-session), the learning stage, then localization at "
      "random positions (exp1, exp2) or a random walk (walk), with errors against the tracker's "
      "estimate and the truth, odometry and nearest-neighbour retrieval baselines, results.md, "
      "results.json and figures in OUT"};
  std::string name, out, session, map, learn_params, localize_params, world;
  unsigned seed = 1;
  bool quick = false, save_views = false;
  int positions = 0;
  double speed = 0.0;
  app.add_option("experiment", name,
                 "exp1 | exp2 | walk | demo (exp2's evaluation, reduced, on the --session given)")
      ->required()
      ->check(CLI::IsMember({"exp1", "exp2", "walk", "demo"}));
  app.add_option("--out", out, "output directory (results.md, results.json, figures)")->required();
  app.add_flag("--quick", quick,
               "reduced version: coarser spacing and fewer positions (about a minute after its "
               "mapping session)");
  CLI::Option* session_opt =
      app.add_option("--session", session,
                     "reuse this mapping session directory instead of running one (the world is "
                     "read from its summary.json)");
  app.add_option("--world", world,
                 "map this world (sim/worlds/NAME.yaml or a file) instead of the experiment's "
                 "own: exp1 two_rooms, exp2 and walk open_lab, --quick tiny")
      ->excludes(session_opt);
  app.add_option("--map", map,
                 "reuse this map file instead of learning (needs --session too, "
                 "for the training images of the retrieval baseline)");
  app.add_option("--learn-params", learn_params,
                 "YAML learning parameters for the map (as tether-learn --params)");
  app.add_option("--localize-params", localize_params,
                 "YAML localizer parameters (as tether-localize --params), e.g. a likelihood "
                 "threshold to try on a recorded --session and --map");
  app.add_option("--seed", seed, "seed of the session, the positions, the noise and the walk")
      ->capture_default_str();
  app.add_option("--positions", positions, "override the number of random test positions");
  app.add_option("--speed", speed, "override the mapping session's simulation speed");
  std::string profile = "realistic";
  app.add_option("--profile", profile,
                 "sensor profile of the simulation (the mapping session, the test views, the "
                 "walk): realistic or ideal")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  std::vector<std::string> sensors_off;
  app.add_option("--sensor-off", sensors_off,
                 "switch these error sources off on top of the profile, in the mapping session "
                 "and the test views (comma separated: laser, timing or a camera source such as "
                 "rocking; tether-sim --sensor-off)")
      ->delimiter(',');
  std::string scene = "mapped";
  app.add_option("--scene", scene,
                 "scene of the test views and the walk: mapped (as the mapping session saw it) "
                 "or changed (other lights, people walking, a box moved, a poster replaced)")
      ->capture_default_str();
  app.add_flag("--save-views", save_views,
               "also write every test view to OUT/views/NNN_view_DEG.png (position, world "
               "heading): to see what a rejected estimate looked at");
  bool no_peer = false;
  app.add_flag("--no-peer", no_peer,
               "do not build and run the structure-based peer (features/) beside tether "
               "(OUT/features.tfm, the features_* keys; in the walk, the EKF fed by its fixes)");
  CLI11_PARSE(app, argc, argv);

  try {
    if (!map.empty() && session.empty()) {
      throw std::invalid_argument("--map needs --session (the training images of the map)");
    }
    ExperimentOptions o;
    o.spec = experimentSpec(parseExperimentKind(name), quick, seed, world);
    o.spec.profile = tether::sim::sensorProfileFromName(profile);
    o.spec.sensors_off = sensors_off;
    o.spec.scene = scene;
    o.spec.peer = !no_peer;
    if (positions > 0) o.spec.positions = positions;
    if (speed > 0) o.spec.session_speed = speed;
    o.out_dir = out;
    if (save_views) o.spec.views_dir = (std::filesystem::path(out) / "views").string();
    o.session_dir = session;
    o.map_file = map;
    o.learn_params_file = learn_params;
    if (!localize_params.empty()) {
      o.spec.localizer = tether::localization::readLocalizerParams(localize_params);
      o.spec.localizer_params_file = localize_params;
    }
    o.log = [&](const std::string& s) {
      std::cerr << "tether-experiment " << name << ": " << s << "\n";
    };
    o.log(o.spec.title + ", seed " + std::to_string(seed));
    const ExperimentOutcome r = runExperiment(o);
    if (o.spec.kind == ExperimentKind::kDemo) {
      // A person reads this one: a few lines, the tables and the JSON are in the files.
      std::ifstream in(std::filesystem::path(session) / "summary.json");
      nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
      if (!summary.is_object()) summary = nlohmann::json::object();
      std::cout << demoSummary(summary, r.metrics, session, r.files);
      return 0;
    }
    std::cerr << "\n" << r.markdown << "\n";
    for (const auto& f : r.files)
      std::cerr << "tether-experiment " << name << ": wrote " << f << "\n";
    std::cout << r.metrics.dump() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tether-experiment " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}
