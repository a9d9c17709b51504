#include "experiments/demo_summary.h"

#include <cstdio>
#include <filesystem>

namespace tether::experiments {
namespace {

namespace fs = std::filesystem;

// `j` at a JSON pointer ("/a/b"), or null.
const nlohmann::json& at(const nlohmann::json& j, const std::string& pointer) {
  static const nlohmann::json kNull;
  const nlohmann::json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p) : kNull;
}

// A number with `fmt`, or "n/a".
std::string num(const nlohmann::json& v, const char* fmt) {
  if (!v.is_number()) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return buf;
}

std::string mappingLines(const nlohmann::json& s) {
  std::string out = "Mapped world '" + s.value("world", std::string("?")) + "' (sensor profile " +
                    s.value("profile", std::string("?")) + "): " + num(at(s, "/captures"), "%.0f") +
                    " images captured of " + num(at(s, "/captures_planned"), "%.0f") +
                    " planned, in " + num(at(s, "/sim_s"), "%.0f") + " s of robot time.\n";
  out += "  Capture poses against the truth: the tether's " +
         num(at(s, "/capture_error/fused_cm/mean"), "%.2f") + " cm mean (" +
         num(at(s, "/capture_error/fused_cm/max"), "%.2f") + " cm max), odometry alone " +
         num(at(s, "/capture_error/odometry_cm/mean"), "%.1f") + " cm.\n";
  return out;
}

std::string localizationLines(const nlohmann::json& m) {
  const nlohmann::json& views = at(m, "/positions");
  const nlohmann::json& rejected = at(m, "/rejected");
  std::string placed = "n/a";
  if (views.is_number() && rejected.is_number())
    placed = std::to_string(views.get<int>() - rejected.get<int>()) + " of " +
             std::to_string(views.get<int>());
  std::string out = "Single images at random poses: " + placed + " localized, " +
                    num(at(m, "/mean_cm"), "%.1f") + " cm mean error against the tracker (" +
                    num(at(m, "/truth/mean_cm"), "%.1f") +
                    " cm against the truth; the paper's real robots: 17 cm);\n";
  out += "  nearest-neighbour image retrieval " + num(at(m, "/nn_retrieval_mean_cm"), "%.1f") +
         " cm, odometry " + num(at(m, "/odometry_mean_cm"), "%.1f") + " cm";
  if (at(m, "/features_views").is_number())
    out += ", the structure-based peer " + num(at(m, "/features_mean_cm"), "%.1f") + " cm with " +
           num(at(m, "/features_rejected"), "%.0f") + " rejected";
  return out + ".\n";
}

}  // namespace

std::string demoSummary(const nlohmann::json& session, const nlohmann::json& metrics,
                        const std::string& session_dir, const std::vector<std::string>& files) {
  std::string out = mappingLines(session) + localizationLines(metrics);
  out += "Pictures to open:\n";
  for (const char* name : {"trajectories.png", "odometry_error.png"}) {
    const fs::path p = fs::path(session_dir) / name;
    if (fs::exists(p)) out += "  " + p.string() + "\n";
  }
  for (const auto& f : files)
    if (fs::path(f).extension() == ".png") out += "  " + f + "\n";
  for (const auto& f : files)
    if (fs::path(f).filename() == "results.md") out += "Every figure: " + f + "\n";
  return out;
}

}  // namespace tether::experiments
