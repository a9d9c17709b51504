#include "features/localize_with_features.h"

#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/shutdown_signal.h"
#include "features/feature_fix_json.h"
#include "features/feature_map_file.h"
#include "tether/image_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace tether::features {
namespace {

int serveLcm(const FeatureLocalizer& loc, const FeatureLocalizeRun& run) {
  common::installShutdownHandlers();
  common::LcmNode node(common::resolveLcmUrl(run.url), run.prefix);
  int64_t images = 0, accepted = 0, failed = 0;
  std::optional<pose_estimate_t> robot;  // its heading hints the viewing direction
  node.subscribe<pose_estimate_t>(
      common::channels::kExplorerPose,
      [&](const pose_estimate_t& m, const std::string&) { robot = m; },
      common::validateMessage<pose_estimate_t>);
  node.subscribe<image_t>(
      common::channels::kExplorerCamera,
      [&](const image_t& msg, const std::string& channel) {
        try {
          constexpr int64_t kMaxPoseAgeUs = 1000000;
          std::optional<double> hint = run.heading_hint;
          if (!hint && robot && std::abs(msg.utime - robot->utime) <= kMaxPoseAgeUs)
            hint = robot->pose.theta;
          const FeatureFix r = loc.localize(common::decodeImage(msg), hint);
          // No likelihood: the fix is judged by its inliers and reprojection error.
          node.publish(
              common::channels::kVisualFix,
              common::visualFix(msg.utime, r.pose, r.covariance, 0.0, r.inliers, r.accepted));
          ++images;
          accepted += r.accepted;
        } catch (const std::exception& e) {
          ++failed;  // one bad image never stops the process
          std::cerr << "tether-localize: " << channel << " utime " << msg.utime << ": " << e.what()
                    << "\n";
        }
      },
      common::validateMessage<image_t>);
  std::cerr << "tether-localize (features): " << node.url() << ", listening on "
            << node.channel(common::channels::kExplorerCamera) << "\n";
  while (!common::shutdownRequested()) {
    if (!node.handle(200)) {
      if (common::shutdownRequested()) break;
      std::cerr << "tether-localize: LCM error: " << node.lastError() << "\n";
      return 1;
    }
  }
  std::cerr << "tether-localize: " << images << " images, " << accepted << " accepted, " << failed
            << " failed, " << node.badMessageCount() << " bad messages\n";
  return 0;
}

}  // namespace

void addFeatureOptions(CLI::App& app, FeatureLocalizeRun* run) {
  app.add_option("--solver", run->solver,
                 "--method features: planar_attitude (the camera's height fixed, its pitch and "
                 "roll free: a rocking robot; hypotheses from 2-point planar and AP3P RANSAC), "
                 "planar (3-DoF RANSAC, 2 points a hypothesis, the camera's height and tilt "
                 "fixed) or p3p (6-DoF AP3P RANSAC read onto the plane)")
      ->capture_default_str();
  app.add_option("--min-inliers", run->params.min_inliers,
                 "--method features: accept with at least this many inliers")
      ->capture_default_str();
  app.add_option("--max-rms-px", run->params.max_rms_px,
                 "--method features: ... and an inlier rms reprojection error at most this")
      ->capture_default_str();
}

int runFeatureLocalize(FeatureLocalizeRun run) {
  run.params.solver = parseSolver(run.solver);
  const FeatureLocalizer loc(loadFeatureMap(run.map_file), run.params);
  if (run.lcm) return serveLcm(loc, run);
  int failures = 0;
  for (const std::string& file : run.images) {
    nlohmann::json j;
    j["image"] = file;
    const cv::Mat gray =
        std::filesystem::is_regular_file(file) ? cv::imread(file, cv::IMREAD_GRAYSCALE) : cv::Mat();
    try {
      if (gray.empty())
        throw std::invalid_argument("no such file, or not an image format OpenCV reads");
      j.update(toJson(loc.localize(gray, run.heading_hint), run.params.solver));
    } catch (const std::invalid_argument& e) {
      const std::string msg = "image " + file + ": " + e.what();
      std::cerr << "tether-localize: " << msg << "\n";
      j["error"] = msg;
      ++failures;
    }
    std::cout << j.dump() << std::endl;
  }
  return failures ? 2 : 0;
}

}  // namespace tether::features
