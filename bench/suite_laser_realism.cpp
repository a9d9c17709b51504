// Suite `laser_realism [LOG ...]`: does the simulated modern scanner look like a real one?
// The statistics of single scans (datasets/scan_statistics.h: residuals about walls by range and
// incidence, mixed pixels at depth discontinuities, dropouts) of real CARMEN logs (SICK
// scanners in real buildings; every *.log.gz of ../shared/data/carmen by default) and of
// simulated scans with each log's beam geometry, taken at random free poses of every shipped
// world with the `sick_lms1xx` error sources and the logs' 1 cm output steps. `real` and `sim`
// hold the same keys; `comparison` lists the keys that must agree within a factor of 1.5.
// The suite always simulates the realistic scanner, whatever --profile says.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

#include "bench/shared_data_dir.h"
#include "bench/suite_registry.h"
#include "common/angle.h"
#include "datasets/carmen_log.h"
#include "datasets/scan_statistics.h"
#include "datasets/scan_statistics_json.h"
#include "sim/laser_params.h"
#include "sim/realistic_laser.h"
#include "sim/world.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;
using common::Pose2;

constexpr double kFactor = 1.5;
constexpr double kLogResolution = 0.01;  // m: the logs' ranges are whole centimetres

struct Geometry {
  int beams = 0;
  double angle_min = 0, increment = 0;
};

// The scanner the logs are compared with: the modern device's error sources, output steps as
// the logs were recorded, their beam geometry.
sim::LaserParams modernScanner(const Geometry& g) {
  sim::LaserParams lp;
  lp.beams = g.beams;
  lp.range_min = 0.05;
  lp.range_max = datasets::kCarmenNoReturn;
  lp.errors = sim::laserDevicePreset("sick_lms1xx");
  lp.errors.enabled = true;
  lp.errors.resolution = kLogResolution;
  return lp;
}

// A random pose on the free floor of `w`, heading uniform.
Pose2 freePose(const sim::World& w, std::mt19937_64& rng) {
  const auto [lo, hi] = w.bounds();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 100000; ++k) {
    const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u(rng),
                            lo.y() + (hi.y() - lo.y()) * u(rng));
    if (w.roomAt(p) < 0 || w.clearance(p) < 0.3 || w.insideBox(p)) continue;
    return {p.x(), p.y(), common::kPi * (2 * u(rng) - 1)};
  }
  throw std::runtime_error("world '" + w.name + "' has no free floor");
}

std::string fmt(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

// The comparison as a Markdown table (docs/RESULTS.md renders it).
std::string markdownTable(const nlohmann::json& out, const BenchOptions& opt) {
  std::ostringstream md;
  md << "| statistic | real (CARMEN, " << out["real"]["scans"].get<int64_t>() << " scans) | sim ("
     << out["sim_device"].get<std::string>() << ", " << out["sim"]["scans"].get<int64_t>()
     << " scans) | sim / real | within " << kFactor << " |\n|---|---|---|---|---|\n";
  for (const auto& c : out["comparison"]) {
    const std::string key = c["key"];
    const bool cm = key.find("_cm") != std::string::npos;
    const int digits = cm ? 2 : 4;
    md << "| " << key << " | " << fmt(c["real"], digits) << " | " << fmt(c["sim"], digits) << " | "
       << fmt(c["ratio"], 2) << " | " << (c["within"].get<bool>() ? "yes" : "**no**") << " |\n";
  }
  md << "\nNot compared (they depend on the buildings more than on the scanner):\n\n"
     << "| statistic | real | sim |\n|---|---|---|\n";
  for (const char* k : {"edges", "walls", "wall_points", "isolated_point_rate", "valid_fraction",
                        "edge_dropout_rate"}) {
    const auto& r = out["real"][k];
    const auto& s = out["sim"][k];
    const bool integer = r.is_number_integer();
    md << "| " << k << " | " << (integer ? std::to_string(r.get<int64_t>()) : fmt(r, 4)) << " | "
       << (integer ? std::to_string(s.get<int64_t>()) : fmt(s, 4)) << " |\n";
  }
  for (const auto& [bin, rate] : out["real"]["mixed_pixel_rate_by_step_m"].items()) {
    md << "| mixed_pixel_rate at steps of " << bin << " m | " << fmt(rate, 3) << " | "
       << fmt(out["sim"]["mixed_pixel_rate_by_step_m"][bin], 3) << " |\n";
  }
  md << "\nPer log (real / sim with its beam geometry):\n\n"
     << "| log | beams | residual_rms_cm | mixed_pixel_rate | dropout_rate "
        "|\n|---|---|---|---|---|\n";
  for (const auto& l : out["logs"]) {
    auto pair = [&](const char* k, int digits) {
      return fmt(l["real"][k], digits) + " / " + fmt(l["sim"][k], digits);
    };
    md << "| " << l["log"].get<std::string>() << " | " << l["beams_per_scan"].get<int>() << " | "
       << pair("residual_rms_cm", 2) << " | " << pair("mixed_pixel_rate", 3) << " | "
       << pair("dropout_rate", 4) << " |\n";
  }
  md << "\n`tether-bench laser_realism --seed " << opt.seed << (opt.quick ? " --quick" : "")
     << "`, " << out["scans_per_log"].get<int>() << " scans per log.\n";
  return md.str();
}

nlohmann::json runLaserRealism(const BenchOptions& opt) {
  const std::vector<std::string> logs = carmenLogs(opt.args);
  const int cap = opt.quick ? 60 : 600;  // scans per log, real and simulated alike
  std::vector<sim::World> worlds;
  for (const auto& name : sim::worldNames()) worlds.push_back(sim::loadWorld(name));
  std::mt19937_64 rng(opt.seed);

  datasets::ScanStatistics real_all, sim_all;
  std::vector<datasets::ScanStatistics> sim_by_world(worlds.size());
  nlohmann::json per_log = nlohmann::json::array();
  for (const auto& path : logs) {
    const datasets::CarmenLog log = datasets::readCarmenLog(path);
    if (log.scans.empty()) continue;
    const Geometry g{static_cast<int>(log.scans[0].ranges.size()), log.scans[0].angle_min,
                     log.scans[0].angle_increment};
    const int n = std::min<int>(cap, static_cast<int>(log.scans.size()));
    datasets::ScanStatistics real, simulated;
    for (int k = 0; k < n; ++k) {
      // Evenly through the log, so a capped run still sees all of the building.
      const auto& s = log.scans[static_cast<size_t>(k) * log.scans.size() / n];
      real.add(datasets::scanStatistics(datasets::laserScanOf(s)));
    }
    const sim::LaserParams lp = modernScanner(g);
    for (int k = 0; k < n; ++k) {
      const size_t wi = k % worlds.size();
      const Pose2 pose = freePose(worlds[wi], rng);
      auto ranges = sim::simulateRealisticScan(worlds[wi].blockingSegments(),
                                               sim::ScanMotion::still(pose, {}), g.angle_min,
                                               g.increment, lp, rng);
      const auto scan = tracker::LaserScan::uniform(std::move(ranges), g.angle_min, g.increment,
                                                    0.0, datasets::kCarmenNoReturn);
      const auto st = datasets::scanStatistics(scan);
      simulated.add(st);
      sim_by_world[wi].add(st);
    }
    nlohmann::json j;
    j["log"] = fs::path(path).filename().string();
    j["beams_per_scan"] = g.beams;
    j["angle_increment_deg"] = common::rad2deg(g.increment);
    j["real"] = datasets::scanStatisticsJson(real);
    j["sim"] = datasets::scanStatisticsJson(simulated);
    per_log.push_back(j);
    real_all.add(real);
    sim_all.add(simulated);
    std::cerr << "laser_realism: " << j["log"].get<std::string>() << ": " << n
              << " scans each, residual rms real " << j["real"]["residual_rms_cm"].get<double>()
              << " cm, sim " << j["sim"]["residual_rms_cm"].get<double>() << " cm\n";
  }
  nlohmann::json out;
  out["real"] = datasets::scanStatisticsJson(real_all);
  out["sim"] = datasets::scanStatisticsJson(sim_all);
  out["profile"] = "realistic";  // whatever --profile says: the simulated side is realistic
  out["sim_device"] = "sick_lms1xx";
  out["sim_resolution_m"] = kLogResolution;
  out["scans_per_log"] = cap;
  out["logs"] = per_log;
  for (size_t i = 0; i < worlds.size(); ++i) {
    out["sim_by_world"][worlds[i].name] = datasets::scanStatisticsJson(sim_by_world[i]);
  }
  out["factor"] = kFactor;
  out["comparison"] = datasets::compareScanStatistics(out["real"], out["sim"], kFactor);
  bool all = true;
  for (const auto& c : out["comparison"]) all = all && c["within"].get<bool>();
  out["all_within"] = all;
  out["markdown"] = markdownTable(out, opt);
  return out;
}

const bool registered = registerSuite(
    "laser_realism",
    "real CARMEN scans against simulated ones (sick_lms1xx): wall residuals, mixed pixels, "
    "dropouts [args: LOG ...]",
    runLaserRealism);

}  // namespace
}  // namespace tether::bench
