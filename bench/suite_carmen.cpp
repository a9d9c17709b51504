// Suite `carmen [LOG ...]`: the laser three-plane detector, configured as tether-base is for
// the profile's scanner (bench/tracker_for_profile.h), whole-scan search, over every FLASER scan of
// real CARMEN logs (buildings without any target: every detection is false). Default logs: every
// *.log.gz in ../shared/data/carmen relative to the repository root (found from
// $TETHER_SHARED_DATA, the working directory, or the executable's build/bin folder).
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "bench/shared_data_dir.h"
#include "bench/suite_registry.h"
#include "bench/tracker_for_profile.h"
#include "common/angle.h"
#include "datasets/carmen_log.h"
#include "datasets/scan_statistics.h"
#include "tracker/laser_target_tracker.h"

namespace tether::bench {
namespace {

namespace fs = std::filesystem;

nlohmann::json runCarmen(const BenchOptions& opt) {
  const std::vector<std::string> logs = carmenLogs(opt.args);
  const tracker::LaserTargetTracker tracker(laserTrackerParams(opt));
  nlohmann::json per_log = nlohmann::json::array();
  int64_t scans = 0, detections = 0;
  double seconds = 0;
  for (const auto& path : logs) {
    const datasets::CarmenLog log = datasets::readCarmenLog(path);
    const int limit = opt.quick ? std::min<int>(200, log.scans.size()) : log.scans.size();
    int64_t det = 0;
    std::map<std::string, int64_t> reasons;
    nlohmann::json found = nlohmann::json::array();  // every false detection, for a look
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < limit; ++k) {
      const auto& s = log.scans[k];
      const auto res = tracker.detect(datasets::laserScanOf(s));
      if (res) {
        ++det;
        const auto& d = *res.detection;
        found.push_back({{"scan", k},
                         {"range_m", d.triplet.rho},
                         {"bearing_deg", common::rad2deg(d.triplet.phi)},
                         {"visible_fins", d.visible_fins},
                         {"beams", d.used_beams.size()},
                         {"residual_rms_cm", 100.0 * d.residual_rms},
                         {"quality", d.quality}});
      } else {
        ++reasons[res.reason];
      }
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j;
    j["log"] = fs::path(path).filename().string();
    j["scans"] = limit;
    j["beams_per_scan"] = log.scans.empty() ? 0 : static_cast<int>(log.scans[0].ranges.size());
    j["detections"] = det;
    j["false_detections_per_1000"] = limit ? 1000.0 * det / limit : 0.0;
    j["rejections_by_reason"] = reasons;
    j["false_detections"] = found;
    j["scans_per_s"] = dt > 0 ? limit / dt : 0.0;
    per_log.push_back(j);
    std::cerr << "carmen: " << path << ": " << det << " detections in " << limit << " scans\n";
    scans += limit;
    detections += det;
    seconds += dt;
  }
  nlohmann::json out;
  out["logs"] = per_log;
  out["scans"] = scans;
  out["false_detections"] = detections;
  out["false_detections_per_1000"] = scans ? 1000.0 * detections / scans : 0.0;
  out["scans_per_s"] = seconds > 0 ? scans / seconds : 0.0;
  return out;
}

const bool registered = registerSuite(
    "carmen", "laser target detector on real CARMEN logs (no target): false detections per 1000",
    runCarmen);

}  // namespace
}  // namespace tether::bench
