// Suite `experiments`: the paper's experiments (§1.6) end to end, each a tether-experiment
// subprocess (mapping session, learning, evaluation): exp1, exp2, and the random walk in exp2's
// map, and exp2_changed (exp2's map localizing in the changed scene). Reports the headline
// numbers from their results.json. Arguments: any of exp1, exp2, exp2_changed, walk to run only
// those (the last two need exp2), and "keep" to keep the output directory.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>

#include "bench/experiment_runs.h"
#include "bench/suite_registry.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

nlohmann::json runExperimentsSuite(const BenchOptions& opt) {
  std::set<std::string> which(opt.args.begin(), opt.args.end());
  const bool keep = which.erase("keep") > 0;
  if (which.empty()) which = {"exp1", "exp2", "exp2_changed", "walk"};
  if (which.count("walk") || which.count("exp2_changed")) which.insert("exp2");
  const fs::path root =
      fs::temp_directory_path() / ("tether_bench_experiments_" + std::to_string(::getpid()));
  fs::remove_all(root);
  nlohmann::json out;
  out["seed"] = opt.seed;
  nlohmann::json warnings = nlohmann::json::array();
  auto note = [&](const std::string& name, const nlohmann::json& r) {
    for (const auto& w : r.value("warnings", nlohmann::json::array())) {
      warnings.push_back(name + ": " + w.get<std::string>());
    }
  };
  double wall = 0.0;
  // One experiment failing (e.g. its mapping session stalls with too few captures) is
  // reported under its key; the others still run.
  auto guarded = [&](const std::string& key, const std::function<void()>& fn) {
    try {
      fn();
    } catch (const std::exception& e) {
      out[key] = {{"error", e.what()}};
      warnings.push_back(key + ": " + e.what());
    }
  };
  if (which.count("exp1"))
    guarded("exp1", [&] {
      const auto r = runExperiment("exp1", root / "exp1", opt, "", &wall);
      const auto& m = r["metrics"];
      out["exp1"] = {{"mean_cm", pick(m, "mean_cm")},
                     {"rejected", pick(m, "rejected")},
                     {"rejected_unmapped", pick(m, "rejected_unmapped")},
                     {"four_view_mean_cm", pick(m, "four_view_mean_cm")},
                     {"four_view_rejected", pick(m, "four_view_rejected")},
                     {"one_view_by_direction", pick(m, "one_view_by_direction")},
                     {"positions", pick(m, "positions")},
                     {"truth_mean_cm", m["truth"]["mean_cm"]},
                     {"landmarks", r["landmarks"]},
                     {"wall_s", wall}};
      peerFigures(m, &out["exp1"]);
      out["nn_retrieval"]["exp1_mean_cm"] = pick(m, "nn_retrieval_mean_cm");
      note("exp1", r);
    });
  if (which.count("exp2"))
    guarded("exp2", [&] {
      const auto r = runExperiment("exp2", root / "exp2", opt, "", &wall);
      const auto& m = r["metrics"];
      out["exp2"] = exp2Figures(r, wall);
      out["nn_retrieval"]["exp2_mean_cm"] = pick(m, "nn_retrieval_mean_cm");
      note("exp2", r);
    });
  // The map of exp2 in the changed scene: other lights, people, a box moved, a poster replaced.
  if (which.count("exp2_changed") && !out["exp2"].contains("error"))
    guarded("exp2_changed", [&] {
      const fs::path e2 = root / "exp2";
      const auto r = runExperiment("exp2", root / "exp2_changed", opt,
                                   " --scene changed --session '" + (e2 / "session").string() +
                                       "' --map '" + (e2 / "map.tlm").string() + "'",
                                   &wall);
      out["exp2_changed"] = exp2Figures(r, wall);
      note("exp2_changed", r);
    });
  if (which.count("walk") && !out["exp2"].contains("error"))
    guarded("walk", [&] {
      const fs::path e2 = root / "exp2";
      const auto r = runExperiment("walk", root / "walk", opt,
                                   " --session '" + (e2 / "session").string() + "' --map '" +
                                       (e2 / "map.tlm").string() + "'",
                                   &wall);
      const auto& m = r["metrics"];
      out["walk"] = {{"vision_end_cm", pick(m, "vision_end_cm")},
                     {"odometry_end_cm", pick(m, "odometry_end_cm")},
                     {"fused_end_cm", pick(m, "fused_end_cm")},
                     {"vision_end_accepted", pick(m, "vision_end_accepted")},
                     {"vision_look_again_end_cm", pick(m, "vision_look_again_end_cm")},
                     {"vision_look_again_views", pick(m, "vision_look_again_views")},
                     {"truth", m["truth"]},
                     {"wall_s", wall}};
      walkPeerFigures(m, &out["walk"]);
      out["nn_retrieval"]["walk_end_cm"] = pick(m, "nn_retrieval_end_cm");
      note("walk", r);
    });
  out["warnings"] = warnings;
  if (keep) {
    out["output_dir"] = root.string();
  } else {
    fs::remove_all(root);
  }
  return out;
}

const bool registered = registerSuite(
    "experiments",
    "the paper's experiments end to end (exp1, exp2, exp2 in the changed scene, random walk): "
    "errors in cm [args: exp1 exp2 exp2_changed walk keep]",
    runExperimentsSuite);

}  // namespace
}  // namespace tether::bench
