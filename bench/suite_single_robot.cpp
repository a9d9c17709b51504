// Suite `single_robot`: single-robot localization sessions with a learned map (paper §1.6.2.1,
// "vision-based estimate combined with an odometry prior"), one view per stop against looking
// again after a rejected view (--max-views 4, the default). A 4-heading mapping session of the
// world, tether-learn, then tether-session --single-robot for several walk seeds each way; the
// figures are over the runs (each run's summary.json: error at the stops against truth).
// Arguments: "keep" keeps the working directory.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "bench/sibling_programs.h"
#include "bench/suite_registry.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

nlohmann::json readJson(const fs::path& file) { return readProgramJson(file.string()); }

// The walks of one --max-views setting, summarized.
nlohmann::json walks(const fs::path& root, const std::string& world, const std::string& map,
                     int max_views, const std::vector<unsigned>& seeds,
                     const std::string& profile) {
  const std::string bin = programDir();
  double sum_mean = 0.0, worst_mean = 0.0, largest = 0.0, sum_odometry = 0.0, sum_sim = 0.0,
         wall = 0.0;
  int used = 0, stops = 0, views = 0;
  for (unsigned seed : seeds) {
    const fs::path out = root / ("walk_" + std::to_string(max_views) + "_" + std::to_string(seed));
    wall += runProgram(bin + "/tether-session --single-robot --map '" + map + "' --world " + world +
                           " --walk-steps 20 --speed 30 --seed " + std::to_string(seed) +
                           " --max-views " + std::to_string(max_views) + " --profile " + profile +
                           " --out '" + out.string() + "'",
                       "tether-session --single-robot");
    const nlohmann::json s = readJson(out / "summary.json");
    const auto& e = s["stop_error"];
    const double mean = e["fused_cm"]["mean"].get<double>();
    sum_mean += mean;
    worst_mean = std::max(worst_mean, mean);
    largest = std::max(largest, e["fused_cm"]["max"].get<double>());
    sum_odometry += e["odometry_cm"]["mean"].get<double>();
    sum_sim += s["sim_s"].get<double>();
    used += s["fixes"].value("used", 0);
    stops += s["steps"]["done"].get<int>();
    views += s.contains("views") ? s["views"].value("total", 0) : s["steps"]["done"].get<int>();
  }
  const double n = static_cast<double>(seeds.size());
  return {{"runs", seeds.size()},
          {"fused_mean_cm", sum_mean / n},
          {"fused_worst_run_mean_cm", worst_mean},
          {"fused_max_cm", largest},
          {"odometry_mean_cm", sum_odometry / n},
          {"fixes_used", used},
          {"stops", stops},
          {"views", views},
          {"sim_s_per_run", sum_sim / n},
          {"wall_s_per_run", wall / n}};
}

nlohmann::json runSingleRobotSuite(const BenchOptions& opt) {
  const bool keep = std::find(opt.args.begin(), opt.args.end(), "keep") != opt.args.end();
  const std::string world = opt.world.empty() ? "tiny" : opt.world;
  // The experiments' spacings: 20 cm on tiny (the demo's), 25 cm elsewhere (exp2's).
  const std::string spacing = world == "tiny" ? "0.2" : "0.25";
  const fs::path root =
      fs::temp_directory_path() / ("tether_bench_single_robot_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string bin = programDir();
  const fs::path session = root / "mapping";
  const double mapping_s =
      runProgram(bin + "/tether-session --world " + world + " --spacing " + spacing +
                     " --headings 4 --speed 40 --seed " + std::to_string(opt.seed) + " --profile " +
                     profileName(opt) + " --out '" + session.string() + "'",
                 "tether-session (mapping)");
  const std::string map = (root / "map.tlm").string();
  // Under the realistic profile the camera is calibrated first, as a user would, and the map
  // learned from undistorted images (the localizer undistorts with the map's calibration).
  const std::string calibration =
      opt.profile == sim::SensorProfile::kRealistic
          ? calibrateExplorerCamera((root / "calibration").string(), world, opt.seed)
          : "";
  runProgram(bin + "/tether-learn '" + session.string() + "' --out '" + map + "'" + calibration +
                 " --quiet",
             "tether-learn");
  std::vector<unsigned> seeds;
  for (unsigned k = 0; k < (opt.quick ? 2u : 6u); ++k) seeds.push_back(opt.seed + k);

  nlohmann::json out;
  out["world"] = world;
  out["spacing_m"] = std::stod(spacing);
  out["mapping_wall_s"] = mapping_s;
  out["map_landmarks"] = readJson(root / "map.report" / "report.json").value("kept", -1);
  out["walk_seeds"] = seeds;
  out["one_view"] = walks(root, world, map, 1, seeds, profileName(opt));
  out["up_to_4_views"] = walks(root, world, map, 4, seeds, profileName(opt));
  out["four_views_gain_cm"] = out["one_view"]["fused_mean_cm"].get<double>() -
                              out["up_to_4_views"]["fused_mean_cm"].get<double>();
  if (keep) {
    std::cerr << "bench: kept " << root << "\n";
  } else {
    fs::remove_all(root);
  }
  return out;
}

const bool registered = registerSuite(
    "single_robot",
    "single-robot sessions with a fresh map: stop error fused vs odometry, one view against up to "
    "four per stop",
    runSingleRobotSuite);

}  // namespace
}  // namespace tether::bench
