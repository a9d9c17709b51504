#include "bench/localization_peer.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "common/camera_calibration.h"
#include "features/feature_localizer.h"
#include "features/feature_map_builder.h"
#include "features/feature_map_file.h"

namespace tether::bench {

nlohmann::json peerLocalization(const learning::TrainingSet& set,
                                const landmarks::CameraInfo& camera,
                                const std::vector<PeerTestView>& views, double (*thread_ms)()) {
  std::cerr << "localization: building the structure-based peer's map\n";
  const auto t0 = std::chrono::steady_clock::now();
  features::FeatureMap map = features::buildFeatureMap(set, camera, features::BuildParams{});
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto file = std::filesystem::temp_directory_path() /
                    ("tether_bench_features_" + std::to_string(::getpid()) + ".tfm");
  features::saveFeatureMap(map, file.string());
  const double mb = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
  std::filesystem::remove(file);
  const size_t points = map.points.size();
  const features::FeatureLocalizer loc(std::move(map));
  // Training images undistorted with a calibration: the views are too (timed, as tether's are).
  common::Undistorter undistort;
  if (set.calibration)
    undistort =
        common::Undistorter(*set.calibration, common::undistortedIntrinsics(*set.calibration));
  double cpu = 0.0, sum = 0.0, worst = 0.0;
  int accepted = 0;
  for (const PeerTestView& v : views) {
    const double c0 = thread_ms();
    const cv::Mat image = undistort.empty() ? v.image : undistort(v.image);
    const features::FeatureFix fix = loc.localize(image);  // no hint, as tether's single view
    cpu += thread_ms() - c0;
    if (!fix.accepted) continue;
    ++accepted;
    const double e = 100.0 * std::hypot(fix.pose.x - v.truth.x, fix.pose.y - v.truth.y);
    sum += e;
    worst = std::max(worst, e);
  }
  return {{"map_build_s", build_s},
          {"map_mb", mb},
          {"map_points", points},
          {"ms_per_image", views.empty() ? 0.0 : cpu / views.size()},
          {"single_view",
           {{"images", views.size()},
            {"rejected", static_cast<int>(views.size()) - accepted},
            {"mean_cm", accepted ? sum / accepted : -1.0},
            {"max_cm", accepted ? worst : -1.0}}}};
}

}  // namespace tether::bench
