// Suite `error_sources`: what each error source of the realistic profile costs localization.
// Experiment 2 (tether-experiment exp2: its own mapping session, learning and one-view
// evaluation; --quick: its reduced version on 60 positions) with every source on, then with each
// switched off alone (tether-experiment --sensor-off), then with the ideal profile. The source
// whose removal helps most is the one to spend on first (a better lens, a stiffer mount, a flatter
// floor).
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "bench/experiment_runs.h"
#include "sim/sensor_profile.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

nlohmann::json oneRun(const fs::path& dir, const BenchOptions& opt, const std::string& extra) {
  double wall = 0.0;
  // The reduced experiment's 20 positions leave a mean to one or two outliers: 60 cost seconds.
  const nlohmann::json r =
      runExperiment("exp2", dir, opt, extra + (opt.quick ? " --positions 60" : ""), &wall);
  const auto& m = r["metrics"];
  return {{"mean_cm", pick(m, "mean_cm")},
          {"rejected", pick(m, "rejected")},
          {"positions", pick(m, "positions")},
          {"four_view_mean_cm", pick(m, "four_view_mean_cm")},
          {"truth_mean_cm", m["truth"]["mean_cm"]},
          {"landmarks", r["landmarks"]},
          {"wall_s", wall}};
}

nlohmann::json runErrorSources(const BenchOptions& opt) {
  const fs::path root =
      fs::temp_directory_path() / ("tether_bench_error_sources_" + std::to_string(::getpid()));
  fs::remove_all(root);
  BenchOptions realistic = opt;
  realistic.profile = sim::SensorProfile::kRealistic;
  nlohmann::json out;
  out["experiment"] = opt.quick ? "exp2 --quick" : "exp2";
  out["seed"] = opt.seed;
  out["all_on"] = oneRun(root / "all_on", realistic, "");
  std::cerr << "error_sources: all on " << out["all_on"].dump() << "\n";
  const double base =
      out["all_on"]["mean_cm"].is_number() ? out["all_on"]["mean_cm"].get<double>() : 0.0;
  nlohmann::json sources = nlohmann::json::array();
  for (const std::string& name : sim::errorSourceNames()) {
    nlohmann::json j;
    try {
      j = oneRun(root / name, realistic, " --sensor-off " + name);
      if (j["mean_cm"].is_number()) j["gain_cm"] = base - j["mean_cm"].get<double>();
    } catch (const std::exception& e) {
      j["error"] = e.what();
    }
    j["name"] = name;
    std::cerr << "error_sources: " << name << " off " << j.dump() << "\n";
    sources.push_back(j);
  }
  out["sources"] = sources;
  BenchOptions ideal = opt;
  ideal.profile = sim::SensorProfile::kIdeal;
  out["ideal"] = oneRun(root / "ideal", ideal, "");
  out["profile"] = "realistic";  // the sources are the realistic profile's, whatever --profile
  fs::remove_all(root);
  return out;
}

const bool registered = registerSuite(
    "error_sources",
    "Experiment 2 with each error source of the realistic profile switched off alone: one-view "
    "mean error and rejections (--quick: the reduced experiment)",
    runErrorSources);

}  // namespace
}  // namespace tether::bench
