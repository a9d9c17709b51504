// tether-map-property: the map of a scalar property (radiation, temperature, ...) from a
// session's PROPERTY readings placed at the explorer's tethered poses, with its standard
// deviation, and the same map from odometry-only poses for comparison (property/README.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/channels.h"
#include "common/lcm_log_reader.h"
#include "common/message_validation.h"
#include "property/field_grid_file.h"
#include "property/field_plot.h"
#include "property/reading_pairing.h"

namespace {

namespace fs = std::filesystem;
namespace ch = tether::common::channels;
using namespace tether::property;

struct Options {
  std::string session, property, out, prefix;
  double resolution = 0.05, margin = 0.3;
  PairingOptions pairing;
  bool input_noise = true;
};

struct Recorded {
  std::vector<PoseRecord> poses;
  std::vector<PropertyReading> readings;
  std::string units;
  int64_t invalid = 0;
};

PoseRecord poseRecord(const tether::pose_estimate_t& m) {
  PoseRecord p;
  p.utime = m.utime;
  p.fused = {m.pose.x, m.pose.y};
  p.fused_cov << m.cov[0], m.cov[1], m.cov[3], m.cov[4];
  p.odometry = {m.odometry_pose.x, m.odometry_pose.y};
  return p;
}

Recorded readLog(const std::string& path, const Options& o) {
  Recorded rec;
  tether::common::LcmLogReader log(path);
  const std::string pose_ch = o.prefix + ch::kExplorerPose, prop_ch = o.prefix + ch::kProperty;
  while (const lcm::LogEvent* ev = log.next()) {
    if (ev->channel == pose_ch) {
      tether::pose_estimate_t m;
      if (!tether::common::decodeEvent(*ev, m) || tether::common::validate(m)) {
        ++rec.invalid;
        continue;
      }
      rec.poses.push_back(poseRecord(m));
    } else if (ev->channel == prop_ch) {
      tether::property_reading_t m;
      if (!tether::common::decodeEvent(*ev, m) || tether::common::validate(m)) {
        ++rec.invalid;
        continue;
      }
      if (m.name != o.property) continue;
      rec.units = m.units;
      rec.readings.push_back({m.utime, m.value, m.sigma});
    }
  }
  std::stable_sort(rec.poses.begin(), rec.poses.end(),
                   [](const PoseRecord& a, const PoseRecord& b) { return a.utime < b.utime; });
  return rec;
}

// One map: fit, grid over [lo, hi], files NAME.yaml/_mean.pgm/_sd.pgm/_plot.png.
nlohmann::json mapOne(const Pairing& p, const Options& o, const std::string& units,
                      const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                      const std::string& name) {
  GpOptions gp_options;
  gp_options.input_noise = o.input_noise;
  const GpField gp = GpField::fit(p.samples, gp_options);
  FieldGrid grid = predictGrid(gp, lo, hi, o.resolution);
  grid.property = o.property;
  grid.units = units;
  const std::string yaml = saveFieldGrid(grid, o.out, name);
  saveFieldPlot(grid, p.samples, (fs::path(o.out) / (name + "_plot.png")).string());
  return {{"grid", fs::path(yaml).filename().string()},
          {"samples", p.samples.size()},
          {"length_scale_m", gp.hyper().length_scale},
          {"signal_sigma", gp.hyper().signal_sigma},
          {"mean", gp.meanValue()},
          {"log_marginal_likelihood", gp.logMarginalLikelihood()},
          {"mean_noise_sd", gp.noiseVariance().array().sqrt().mean()}};
}

int run(const Options& o) {
  const Recorded rec = readLog((fs::path(o.session) / "session.lcmlog").string(), o);
  const Pairing fused = pairReadings(rec.poses, rec.readings, PoseSource::kFused, o.pairing);
  const Pairing odo = pairReadings(rec.poses, rec.readings, PoseSource::kOdometry, o.pairing);
  std::cerr << "tether-map-property: " << rec.readings.size() << " readings of '" << o.property
            << "', " << rec.poses.size() << " poses; " << fused.still << " still in "
            << fused.samples.size() << " stops, " << fused.moving << " moving, " << fused.unpaired
            << " unpaired\n";
  if (fused.samples.size() < 3) {
    std::cerr << "tether-map-property: fewer than 3 stops with readings of '" << o.property
              << "' in " << o.session << "\n";
    return 1;
  }
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& s : fused.samples) {
    lo = lo.cwiseMin(s.position);
    hi = hi.cwiseMax(s.position);
  }
  lo.array() -= o.margin;
  hi.array() += o.margin;
  fs::create_directories(o.out);
  nlohmann::json j;
  j["property"] = o.property;
  j["units"] = rec.units;
  j["readings"] = rec.readings.size();
  j["readings_still"] = fused.still;
  j["readings_moving"] = fused.moving;
  j["readings_unpaired"] = fused.unpaired;
  j["invalid_messages"] = rec.invalid;
  j["input_noise"] = o.input_noise;
  j["tethered"] = mapOne(fused, o, rec.units, lo, hi, o.property);
  j["odometry"] = mapOne(odo, o, rec.units, lo, hi, o.property + "_odometry");
  std::ofstream(fs::path(o.out) / (o.property + "_fit.json")) << j.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tether-map-property: map a scalar property from a session's PROPERTY readings"};
  Options o;
  app.add_option("session", o.session, "Session directory (its session.lcmlog)")->required();
  app.add_option("--property", o.property, "The property's name, e.g. radiation_uSv_h")->required();
  app.add_option("--out", o.out, "Output directory")->required();
  app.add_option("--prefix", o.prefix, "Channel prefix of the session");
  app.add_option("--resolution", o.resolution, "m per grid cell")->check(CLI::Range(0.005, 5.0));
  app.add_option("--margin", o.margin, "m of grid around the outermost stop")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-speed", o.pairing.max_speed, "m/s: readings faster than this are left out")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("!--no-input-noise", o.input_noise,
               "Do not inflate the readings' noise by their pose uncertainty");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "tether-map-property: " << e.what() << "\n";
    return 2;
  }
}
