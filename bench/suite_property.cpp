// Suite `property` (issue 29): a mapping session in a world with a scalar field, then
// tether-map-property; the map against the field's truth over the floor a robot's centre can
// reach (inside a room, clear of walls and boxes by the explorer's radius), with tethered poses
// and with odometry-only poses. World: tiny_field unless --world. Arguments: "keep" keeps the
// working directory.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/sibling_programs.h"
#include "bench/suite_registry.h"
#include "property/field_grid_file.h"
#include "sim/scalar_field.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

struct MapScore {
  double rmse = 0.0, coverage_95 = 0.0, mean_sd = 0.0;
  int cells = 0;
};

// Over the grid's cells whose centre lies on the reachable floor.
MapScore score(const property::FieldGrid& g, const sim::World& w, const sim::ScalarField& f) {
  MapScore s;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Eigen::Vector2d p = g.cellCentre(ix, iy);
      if (w.roomAt(p) < 0 || w.insideBox(p) || w.clearance(p) < w.explorer.radius) continue;
      const double e = g.mean(iy, ix) - sim::fieldValue(f, p);
      s.rmse += e * e;
      s.mean_sd += g.sd(iy, ix);
      if (std::abs(e) <= 1.96 * g.sd(iy, ix)) s.coverage_95 += 1;
      ++s.cells;
    }
  }
  if (s.cells == 0) throw std::runtime_error("property: the map covers no reachable floor");
  s.rmse = std::sqrt(s.rmse / s.cells);
  s.mean_sd /= s.cells;
  s.coverage_95 /= s.cells;
  return s;
}

// The field's spread over the same floor, for the normalised RMSE.
double spread(const property::FieldGrid& g, const sim::World& w, const sim::ScalarField& f) {
  double lo = 1e300, hi = -1e300;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const Eigen::Vector2d p = g.cellCentre(ix, iy);
      if (w.roomAt(p) < 0 || w.insideBox(p) || w.clearance(p) < w.explorer.radius) continue;
      lo = std::min(lo, sim::fieldValue(f, p));
      hi = std::max(hi, sim::fieldValue(f, p));
    }
  }
  return hi - lo;
}

nlohmann::json readJson(const fs::path& file) { return readProgramJson(file.string()); }

nlohmann::json runPropertySuite(const BenchOptions& opt) {
  const bool keep = std::find(opt.args.begin(), opt.args.end(), "keep") != opt.args.end();
  const std::string world_name = opt.world.empty() ? "tiny_field" : opt.world;
  const sim::World world = loadBenchWorld(world_name, opt);
  if (world.fields.empty()) throw std::runtime_error("world '" + world_name + "' has no field");
  const sim::ScalarField& field = world.fields.front();
  const fs::path root =
      fs::temp_directory_path() / ("tether_bench_property_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string bin = programDir(), session = (root / "session").string();
  const std::string spacing = world_name.rfind("tiny", 0) == 0 ? "0.3" : "0.5";
  const double session_wall =
      runProgram(bin + "/tether-session --world " + world_name + " --spacing " + spacing +
                     " --headings 1 --speed 40 --seed " + std::to_string(opt.seed) + " --profile " +
                     profileName(opt) + " --out '" + session + "'",
                 "tether-session");
  const std::string out = (root / "map").string();
  const double map_wall = runProgram(bin + "/tether-map-property '" + session + "' --property " +
                                         field.name + " --out '" + out + "'",
                                     "tether-map-property");
  const nlohmann::json fit = readJson(fs::path(out) / (field.name + "_fit.json"));
  const auto tethered = property::loadFieldGrid((fs::path(out) / (field.name + ".yaml")).string());
  const auto odometry =
      property::loadFieldGrid((fs::path(out) / (field.name + "_odometry.yaml")).string());
  const MapScore t = score(tethered, world, field), o = score(odometry, world, field);
  const nlohmann::json summary = readJson(fs::path(session) / "summary.json");
  nlohmann::json j;
  j["world"] = world_name;
  j["profile"] = profileName(opt);
  j["property"] = field.name;
  j["units"] = field.units;
  j["spacing_m"] = std::stod(spacing);
  j["rmse"] = t.rmse;
  j["rmse_odometry_poses"] = o.rmse;
  j["nrmse"] = t.rmse / spread(tethered, world, field);
  j["coverage_95"] = t.coverage_95;
  j["coverage_95_odometry_poses"] = o.coverage_95;
  j["mean_sd"] = t.mean_sd;
  j["cells"] = t.cells;
  j["readings"] = fit["readings"];
  j["readings_still"] = fit["readings_still"];
  j["stops"] = fit["tethered"]["samples"];
  j["length_scale_m"] = fit["tethered"]["length_scale_m"];
  j["sim_s"] = summary.value("sim_s", 0.0);
  j["session_wall_s"] = session_wall;
  j["map_wall_s"] = map_wall;
  const std::string later = "not built yet: discrete items come in a later change";
  j["items_found"] = nullptr;
  j["items_false"] = nullptr;
  j["position_error_cm"] = nullptr;
  j["adaptive_sim_s"] = nullptr;
  j["not_built"] = {{"items_found", later},
                    {"items_false", later},
                    {"position_error_cm", later},
                    {"adaptive_sim_s", "not built yet: the adaptive mode comes in a later change"}};
  if (!keep) fs::remove_all(root);
  return j;
}

const bool registered = registerSuite(
    "property",
    "a scalar field mapped from a session's PROPERTY readings: RMSE with tethered against "
    "odometry-only poses, 95 % band coverage",
    runPropertySuite);

}  // namespace
}  // namespace tether::bench
