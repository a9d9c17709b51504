#include "experiments/experiment_peer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "experiments/experiment_stats.h"
#include "features/feature_map_builder.h"
#include "features/feature_map_file.h"

namespace tether::experiments {

PeerMap buildPeerMap(const learning::TrainingSet& training, const landmarks::CameraInfo& camera,
                     const std::string& file) {
  PeerMap p;
  const auto t0 = std::chrono::steady_clock::now();
  p.map = features::buildFeatureMap(training, camera, features::BuildParams{});
  p.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  features::saveFeatureMap(p.map, file);
  p.map_mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
  p.file = file;
  return p;
}

nlohmann::json peerMetrics(const std::vector<PositionTrial>& trials, const PeerMap& peer,
                           double tether_map_mb, double tether_learning_s) {
  std::vector<common::Pose2> vt_e, vt_r, vg_e, vg_r;
  std::vector<double> ms, tether_ms;
  int rejected = 0, views = 0;
  for (const auto& t : trials) {
    if (!t.peer) continue;
    ++views;
    ms.push_back(1000.0 * t.seconds_peer);
    tether_ms.push_back(1000.0 * t.seconds_vision);
    if (!t.peer->accepted) {
      ++rejected;
      continue;
    }
    vg_e.push_back(t.peer->pose);
    vg_r.push_back(t.truth);
    if (t.tracker.explorer) {
      vt_e.push_back(t.peer->pose);
      vt_r.push_back(t.tracker.explorer->pose);
    }
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return nlohmann::json();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return nlohmann::json(v[v.size() / 2]);
  };
  const ErrorStats vt = errorStats(vt_e, vt_r), vg = errorStats(vg_e, vg_r);
  auto mean = [](const ErrorStats& e) {
    return e.n ? nlohmann::json(e.mean_cm) : nlohmann::json();
  };
  return {{"features_views", views},
          {"features_rejected", rejected},
          {"features_mean_cm", mean(vt)},
          {"features_max_cm", vt.n ? nlohmann::json(vt.max_cm) : nlohmann::json()},
          {"features_truth_mean_cm", mean(vg)},
          {"features_truth_max_cm", vg.n ? nlohmann::json(vg.max_cm) : nlohmann::json()},
          {"features_ms_per_image", median(ms)},
          {"tether_ms_per_image", median(tether_ms)},
          {"features_map_build_s", peer.build_s},
          {"features_map_mb", peer.map_mb},
          {"features_map_points", peer.map.points.size()},
          {"landmarks_map_mb", tether_map_mb},
          {"learning_s", tether_learning_s}};
}

std::string peerSweepMarkdown(const std::vector<ThresholdPoint>& sweep, int min_inliers) {
  std::string s =
      "\n### The peer's acceptance threshold (inliers, rms at most the localizer's)\n\n"
      "| min inliers | rejected | accepted | mean vs tracker | max |\n|---|---|---|---|---|\n";
  char b[160];
  for (const auto& p : sweep) {
    const bool op = static_cast<int>(p.threshold) == min_inliers;
    std::snprintf(b, sizeof b, "| %s%.0f%s | %d | %d | ", op ? "**" : "", p.threshold,
                  op ? "**" : "", p.rejected, p.vs_tracker.n);
    s += b;
    if (p.vs_tracker.n) {
      std::snprintf(b, sizeof b, "%.2f cm | %.1f cm |\n", p.vs_tracker.mean_cm,
                    p.vs_tracker.max_cm);
      s += b;
    } else {
      s += "– | – |\n";
    }
  }
  return s;
}

std::string peerMarkdown(const nlohmann::json& m, const nlohmann::json& p) {
  auto num = [](const nlohmann::json& v, const char* fmt) {
    if (!v.is_number()) return std::string("–");
    char b[32];
    std::snprintf(b, sizeof b, fmt, v.get<double>());
    return std::string(b);
  };
  const nlohmann::json truth = m.value("truth", nlohmann::json::object());
  std::string s =
      "\n## The structure-based peer (features: SIFT map triangulated from the tethered "
      "poses, planar RANSAC with the camera's pitch and roll free)\n\n"
      "| method | rejected | mean vs tracker | mean vs truth | ms per image (median) | map "
      "built in | map size |\n|---|---|---|---|---|---|---|\n";
  s += "| tether (landmarks) | " + num(m.value("rejected", nlohmann::json()), "%.0f") + " of " +
       num(p["features_views"], "%.0f") + " | " +
       num(m.value("mean_cm", nlohmann::json()), "%.2f") + " cm | " +
       num(truth.value("mean_cm", nlohmann::json()), "%.2f") + " cm | " +
       num(p["tether_ms_per_image"], "%.1f") + " | " + num(p["learning_s"], "%.1f") + " s | " +
       num(p["landmarks_map_mb"], "%.2f") + " MB |\n";
  s += "| peer (features) | " + num(p["features_rejected"], "%.0f") + " of " +
       num(p["features_views"], "%.0f") + " | " + num(p["features_mean_cm"], "%.2f") + " cm | " +
       num(p["features_truth_mean_cm"], "%.2f") + " cm | " +
       num(p["features_ms_per_image"], "%.1f") + " | " + num(p["features_map_build_s"], "%.1f") +
       " s | " + num(p["features_map_mb"], "%.2f") + " MB |\n";
  return s;
}

}  // namespace tether::experiments
