#include "bench/experiment_runs.h"

#include <fstream>
#include <stdexcept>

#include "bench/sibling_programs.h"

namespace tether::bench {

nlohmann::json runExperiment(const std::string& name, const std::filesystem::path& out,
                             const BenchOptions& opt, const std::string& extra, double* wall_s) {
  const std::string cmd = programDir() + "/tether-experiment " + name + " --out '" + out.string() +
                          "' --seed " + std::to_string(opt.seed) + " --profile " +
                          profileName(opt) + (opt.quick ? " --quick" : "") + extra;
  *wall_s = runProgram(cmd, "tether-experiment " + name);
  std::ifstream in(out / "results.json");
  if (!in) throw std::runtime_error("no results.json in " + out.string());
  return nlohmann::json::parse(in);
}

nlohmann::json pick(const nlohmann::json& m, const char* key) {
  return m.contains(key) ? m[key] : nlohmann::json();
}

void peerFigures(const nlohmann::json& m, nlohmann::json* out) {
  if (!m.contains("features_views")) return;  // the experiment ran without the peer
  for (const char* k :
       {"features_mean_cm", "features_rejected", "features_views", "features_truth_mean_cm",
        "features_ms_per_image", "tether_ms_per_image", "features_map_build_s", "features_map_mb",
        "features_map_points", "landmarks_map_mb", "learning_s"})
    (*out)[k] = pick(m, k);
}

void walkPeerFigures(const nlohmann::json& m, nlohmann::json* out) {
  for (const char* k : {"stops", "vision_accepted_stops", "fixes_used", "tether_ms_per_image"})
    (*out)[k] = pick(m, k);
  if (!m.contains("features_fused_end_cm")) return;  // the walk ran without the peer
  for (const char* k :
       {"features_vision_end_cm", "features_fused_end_cm", "features_vision_end_accepted",
        "features_accepted_stops", "features_fixes_used", "features_ms_per_image"})
    (*out)[k] = pick(m, k);
}

nlohmann::json exp2Figures(const nlohmann::json& r, double wall_s) {
  const auto& m = r["metrics"];
  nlohmann::json e;
  for (const char* k :
       {"mean_cm", "mean_x_cm", "mean_y_cm", "min_cm", "max_cm", "rejected", "positions",
        "four_view_mean_cm", "four_view_rejected", "odometry_mean_cm", "rejected_unmapped",
        "one_view_by_direction", "one_view_by_facing_distance"}) {
    e[k] = pick(m, k);
  }
  peerFigures(m, &e);
  e["truth_mean_cm"] = m["truth"]["mean_cm"];
  e["truth_four_view_mean_cm"] = m["truth"]["four_view_mean_cm"];
  e["landmarks"] = r["landmarks"];
  e["median_ms_per_image"] = r["median_ms_per_image"];
  e["scene"] = pick(r, "scene");
  e["wall_s"] = wall_s;
  return e;
}

}  // namespace tether::bench
