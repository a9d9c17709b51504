// tether-localize: single-image Bayesian pose estimation with a learned landmark map (paper
// §1.5, issue 8). File mode prints one JSON object per image; --lcm mode subscribes
// EXPLORER_CAMERA and publishes VISUAL_FIX for every image, stamped with the image's utime
// (the robot's EXPLORER_POSE heading, when recent, hints the viewing direction).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/angle.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/number_list.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "features/localize_with_features.h"
#include "landmarks/map_file.h"
#include "localization/localizer_params_reader.h"
#include "localization/map_localizer.h"
#include "localization/same_place_views.h"
#include "localization/sighting_overlay.h"
#include "tether/image_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/visual_fix_t.hpp"

using namespace tether;
using localization::LocalizationResult;

namespace {

nlohmann::json sightingsJson(const LocalizationResult& r) {
  nlohmann::json a = nlohmann::json::array();
  for (const localization::LandmarkSighting& s : r.sightings) {
    nlohmann::json j = {{"view", s.view},
                        {"heading_id", s.heading_id},
                        {"landmark", s.landmark_id},
                        {"predicted", {s.predicted.x(), s.predicted.y()}},
                        {"radius_px", s.radius_px},
                        {"detection_probability", s.detection_probability},
                        {"found", s.found}};
    if (s.found) {
      j["at"] = {s.at.x(), s.at.y()};
      j["correlation"] = s.correlation;
    }
    a.push_back(j);
  }
  return a;
}

nlohmann::json toJson(const LocalizationResult& r) {
  nlohmann::json j;
  j["pose"] = {{"x", r.pose.x}, {"y", r.pose.y}, {"theta", r.pose.theta}};
  std::vector<double> cov(9);
  for (int i = 0; i < 9; ++i) cov[i] = r.covariance(i / 3, i % 3);
  j["covariance"] = cov;
  j["log_likelihood"] = r.log_likelihood;
  j["log_likelihood_ratio"] = r.log_likelihood_ratio;
  j["landmarks_matched"] = r.landmarks_matched;
  j["inliers"] = r.inliers;
  j["landmarks_in_view"] = r.landmarks_in_view;
  j["landmarks_found"] = r.landmarks_found;
  j["candidates"] = r.candidates;
  j["textured_fraction"] = r.textured_fraction;
  j["featureless"] = r.featureless;
  j["heading_id"] = r.heading_id;
  j["hypotheses"] = r.hypotheses;
  // The best verified pose 15+ cm away (e.g. a period of a tiled wall off); null: none.
  if (std::isfinite(r.rival_log_likelihood_ratio))
    j["rival_log_likelihood_ratio"] = r.rival_log_likelihood_ratio;
  else
    j["rival_log_likelihood_ratio"] = nullptr;
  if (r.matched_per_view.size() > 1) j["matched_per_view"] = r.matched_per_view;
  j["accepted"] = r.accepted;
  if (!r.accepted) j["reason"] = r.reason;
  // Accepted under a lower min_log_likelihood_ratio (every other test passed): for --params.
  j["passes_except_ratio"] = r.passes_except_ratio;
  return j;
}

int runLcm(const localization::MapLocalizer& loc, const localization::LocalizeOptions& options,
           const std::string& url, const std::string& prefix, bool fuse_views) {
  common::installShutdownHandlers();
  common::LcmNode node(common::resolveLcmUrl(url), prefix);
  int64_t images = 0, accepted = 0, failed = 0, fused = 0;
  // The robot's EXPLORER_POSE: its heading picks the viewing direction to search when no fixed
  // hint was given (the heading search is then narrow and faster, and a view cannot be taken
  // for another heading group's), its pose is one more start to verify (not a prior: the fix
  // stays the image's, for the filter to fuse with its own), and its odometry pose tells which
  // earlier images were taken at the same place, to be fused.
  std::optional<pose_estimate_t> robot;
  int64_t last_utime = 0;  // message time of the newest image, for STATUS
  localization::SamePlaceViews same_place;
  node.subscribe<pose_estimate_t>(
      common::channels::kExplorerPose,
      [&](const pose_estimate_t& m, const std::string&) { robot = m; },
      common::validateMessage<pose_estimate_t>);
  node.subscribe<image_t>(
      common::channels::kExplorerCamera,
      [&](const image_t& msg, const std::string& channel) {
        try {
          const cv::Mat gray = common::decodeImage(msg);
          loc.checkImage(gray, "image");
          localization::LocalizeOptions o = options;
          constexpr int64_t kMaxPoseAgeUs = 1000000;
          const bool posed = robot && std::abs(msg.utime - robot->utime) <= kMaxPoseAgeUs;
          if (!o.heading_hint && posed) o.heading_hint = robot->pose.theta;
          // Where the robot believes it is: verified besides the search's
          // poses (verify_start), found even when bottom-up matching fails.
          if (!o.start && posed) o.start = common::fromLcm(robot->pose);
          std::vector<localization::LocalizationView> views{{gray, 0.0}};
          if (posed && fuse_views) {
            views = same_place.add(msg.utime, gray, common::fromLcm(robot->odometry_pose));
          } else {
            same_place.clear();
          }
          const LocalizationResult r =
              views.size() > 1 ? loc.localizeViews(views, o) : loc.localize(gray, o);
          node.publish(common::channels::kVisualFix,
                       common::visualFix(msg.utime, r.pose, r.covariance, r.log_likelihood,
                                         r.landmarks_matched, r.accepted));
          // An accepted fix carries these images: none is used again.
          if (r.accepted) same_place.clear();
          ++images;
          accepted += r.accepted;
          fused += views.size() > 1;
        } catch (const std::exception& e) {
          // One bad image never stops the process: count and report it.
          ++failed;
          std::cerr << "tether-localize: " << channel << " utime " << msg.utime << ": " << e.what()
                    << "\n";
        }
        last_utime = std::max(last_utime, msg.utime);
      },
      common::validateMessage<image_t>);
  std::cerr << "tether-localize: " << node.url() << ", listening on "
            << node.channel(common::channels::kExplorerCamera) << ", publishing "
            << node.channel(common::channels::kVisualFix) << "\n";
  auto publishStatus = [&] {
    if (last_utime == 0) return;  // no message time yet
    std::map<std::string, int64_t> counters = {
        {"images", images}, {"accepted", accepted}, {"failed", failed}, {"fused", fused}};
    counters.merge(common::rejectCounters(node));
    node.publish(common::channels::kStatus,
                 common::makeStatus(last_utime, "localizer", "listening", "", 0, 0, counters));
  };
  auto last_status = std::chrono::steady_clock::now();
  while (!common::shutdownRequested()) {
    if (!node.handle(200)) {
      if (common::shutdownRequested()) break;  // the signal interrupted the wait: not an error
      std::cerr << "tether-localize: LCM error: " << node.lastError() << "\n";
      return 1;
    }
    // It runs on the wall clock: a heartbeat every second.
    if (std::chrono::steady_clock::now() - last_status > std::chrono::seconds(1)) {
      last_status = std::chrono::steady_clock::now();
      publishStatus();
    }
  }
  publishStatus();
  std::cerr << "tether-localize: " << images << " images (" << fused
            << " fused with earlier ones of the same place), " << accepted << " accepted, "
            << failed << " failed, " << node.badMessageCount() << " bad messages\n";
  return 0;
}

// The command line.
struct Options {
  std::string map_file, prior_text, sigma_text, url, prefix, method = "landmarks";
  std::vector<std::string> images;
  std::optional<double> heading_hint;
  bool lcm_mode = false, single_views = false, with_sightings = false;
  std::string start_text, fuse_text, params_file, draw_dir, calibration_file;
  features::FeatureLocalizeRun peer;
};

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--map", o.map_file,
                 "map file (format tether-landmark-map; with --method features, a "
                 "tether-feature-map from tether-map-features)")
      ->required();
  app.add_option("--method", o.method,
                 "landmarks (tether's learned landmark models) or features (the "
                 "structure-based peer: local features matched to a triangulated map, pose by "
                 "RANSAC; the same JSON keys where they mean the same)")
      ->check(CLI::IsMember({"landmarks", "features"}))
      ->capture_default_str();
  features::addFeatureOptions(app, &o.peer);
  app.add_option("images", o.images, "images to localize (any format OpenCV reads, as grey)");
  app.add_option("--prior", o.prior_text, "Gaussian prior mean x,y,theta (m, m, rad)");
  app.add_option("--prior-sigma", o.sigma_text, "prior standard deviations s_xy,s_theta (m, rad)");
  app.add_option("--heading-hint", o.heading_hint,
                 "rad: the camera looks roughly this way (restricts the heading search)");
  app.add_option("--start", o.start_text,
                 "x,y,theta (m, m, rad): where the robot believes the (first) image was taken; "
                 "verified besides the search's own poses (not a prior: the estimate is still "
                 "the image's, judged by every test)");
  app.add_flag("--lcm", o.lcm_mode, "process mode: EXPLORER_CAMERA -> VISUAL_FIX");
  app.add_option("--fuse", o.fuse_text,
                 "DEG,...: the images are views of one place, turned by these angles (degrees, "
                 "counter-clockwise) from the first image's; localized together, one JSON object "
                 "for the first image's pose");
  app.add_flag("--single-views", o.single_views,
               "process mode: localize every image alone (no multi-view fix from the images "
               "of one place)");
  app.add_option("--params", o.params_file,
                 "YAML localizer parameters (localization/localizer_params.h; keys not given keep "
                 "their defaults), e.g. min_log_likelihood_ratio: 15");
  app.add_flag("--sightings", o.with_sightings,
               "add `sightings` to each JSON object: every landmark the final guided search "
               "expected in view, with its predicted (u, v), search radius, detection "
               "probability and, when found, where (u, v) and its correlation");
  app.add_option("--draw", o.draw_dir,
                 "DIR: also write DIR/IMAGE_fix.png per image, the image (twice the size) with "
                 "each expected landmark's search window (yellow), found (green) or missed "
                 "(red), and the estimate");
  app.add_option("--calibration", o.calibration_file,
                 "calibration of the camera taking the images (tether-calibrate-camera), when it "
                 "is not the one the map was learned with: images are undistorted with it into "
                 "the map's pinhole camera (default: the map's own calibration, if any)");
  app.add_option("--lcm-url", o.url, "LCM URL (default: $LCM_DEFAULT_URL or the project's)");
  app.add_option("--prefix", o.prefix, "channel prefix");
}

// The structure-based peer's run (tether-localize --method features).
int runFeatures(Options& o) {
  if (!o.fuse_text.empty() || !o.prior_text.empty() || !o.start_text.empty() || o.with_sightings ||
      !o.draw_dir.empty() || !o.params_file.empty() || !o.calibration_file.empty())
    throw std::invalid_argument(
        "--method features takes none of --fuse, --prior, --start, --sightings, --draw, "
        "--params, --calibration");
  o.peer.map_file = o.map_file;
  o.peer.images = o.images;
  o.peer.heading_hint = o.heading_hint;
  o.peer.lcm = o.lcm_mode;
  o.peer.url = o.url;
  o.peer.prefix = o.prefix;
  return features::runFeatureLocalize(o.peer);
}

// The landmark localizer's options from the command line; throws on a bad combination.
localization::LocalizeOptions localizeOptions(const Options& o) {
  if (o.lcm_mode && (o.with_sightings || !o.draw_dir.empty()))
    throw std::invalid_argument("--sightings and --draw are for image files, not --lcm");
  if (!o.draw_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.draw_dir, ec);
    if (!std::filesystem::is_directory(o.draw_dir))
      throw std::invalid_argument("--draw '" + o.draw_dir + "': cannot create the directory");
  }
  if (!o.fuse_text.empty() && o.images.size() < 2)
    throw std::invalid_argument("--fuse needs two or more IMAGEs (not --lcm)");
  if (o.prior_text.empty() != o.sigma_text.empty()) {
    throw std::invalid_argument("--prior and --prior-sigma go together");
  }
  localization::LocalizeOptions options;
  options.heading_hint = o.heading_hint;
  if (!o.start_text.empty()) {
    const auto v = common::parseNumberList(o.start_text, 3, "--start");
    options.start = common::Pose2(v[0], v[1], v[2]);
  }
  if (!o.prior_text.empty()) {
    const auto m = common::parseNumberList(o.prior_text, 3, "--prior");
    const auto s = common::parseNumberList(o.sigma_text, 2, "--prior-sigma");
    if (!(s[0] > 0.0 && s[1] > 0.0)) {
      throw std::invalid_argument("--prior-sigma '" + o.sigma_text + "': expected positive values");
    }
    localization::PosePrior p;
    p.mean = Eigen::Vector3d(m[0], m[1], m[2]);
    p.information =
        Eigen::Vector3d(1 / (s[0] * s[0]), 1 / (s[0] * s[0]), 1 / (s[1] * s[1])).asDiagonal();
    options.prior = p;
  }
  return options;
}

// Image files: one JSON object per image, or one for the views of one place (--fuse).
class FileLocalization {
 public:
  FileLocalization(const localization::MapLocalizer& loc, const Options& o,
                   const localization::LocalizeOptions& options)
      : loc_(loc), o_(o), options_(options) {}

  int run() const { return o_.fuse_text.empty() ? eachImage() : fused(); }

 private:
  cv::Mat readImage(const std::string& file) const {
    // Checked first: OpenCV would warn about a missing file on its own, unasked.
    if (!std::filesystem::is_regular_file(file))
      throw localization::LocalizerInputError("image " + file + ": no such file");
    const cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
    if (gray.empty()) {
      throw localization::LocalizerInputError("image " + file +
                                              ": cannot read it (missing, empty or not an image "
                                              "format OpenCV reads)");
    }
    loc_.checkImage(gray, "image " + file);
    return gray;
  }
  // --sightings and --draw: what the final guided search saw, as JSON and drawn per view.
  void explain(const LocalizationResult& r, const std::vector<cv::Mat>& views,
               const std::vector<std::string>& files, nlohmann::json* j) const {
    if (o_.with_sightings) (*j)["sightings"] = sightingsJson(r);
    if (o_.draw_dir.empty()) return;
    for (std::size_t k = 0; k < views.size(); ++k) {
      const std::string out = (std::filesystem::path(o_.draw_dir) /
                               (std::filesystem::path(files[k]).stem().string() + "_fix.png"))
                                  .string();
      if (!cv::imwrite(
              out, localization::drawSightings(loc_.undistorted(views[k]), r, static_cast<int>(k))))
        throw std::runtime_error("--draw: cannot write " + out);
    }
  }
  int fused() const {
    const auto deg = common::parseNumberList(o_.fuse_text, o_.images.size() - 1, "--fuse");
    std::vector<localization::LocalizationView> views;
    std::vector<cv::Mat> grays;
    for (std::size_t k = 0; k < o_.images.size(); ++k) {
      grays.push_back(readImage(o_.images[k]));
      views.push_back({grays.back(), k ? common::deg2rad(deg[k - 1]) : 0.0});
    }
    const LocalizationResult r = loc_.localizeViews(views, options_);
    nlohmann::json j;
    j["images"] = o_.images;
    j.update(toJson(r));
    explain(r, grays, o_.images, &j);
    std::cout << j.dump() << std::endl;
    return 0;
  }
  int eachImage() const {
    int failures = 0;
    for (const std::string& file : o_.images) {
      nlohmann::json j;
      j["image"] = file;
      try {
        const cv::Mat gray = readImage(file);
        const LocalizationResult r = loc_.localize(gray, options_);
        j.update(toJson(r));
        explain(r, {gray}, {file}, &j);
      } catch (const localization::LocalizerInputError& e) {
        const std::string msg = std::string(e.what()).rfind("image ", 0) == 0
                                    ? e.what()
                                    : "image " + file + ": " + e.what();
        std::cerr << "tether-localize: " << msg << "\n";
        j["error"] = msg;
        ++failures;
      }
      std::cout << j.dump() << std::endl;
    }
    return failures ? 2 : 0;
  }

  const localization::MapLocalizer& loc_;
  const Options& o_;
  const localization::LocalizeOptions& options_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-localize: estimate the robot pose from single images with a learned landmark map "
      "(tether-learn). Prints one JSON object per image: pose (m, rad), covariance (3x3 "
      "row-major), log_likelihood(_ratio), landmarks_matched, landmarks_in_view and _found (by "
      "the guided search), hypotheses (poses verified), rival_log_likelihood_ratio (the best "
      "verified pose 15+ cm away, e.g. a period of a tiled wall off; null: none), accepted "
      "(false: rejected, see reason; do not use), passes_except_ratio (every test but the "
      "likelihood-ratio threshold passed). With --lcm, "
      "subscribes EXPLORER_CAMERA and publishes VISUAL_FIX; without --heading-hint the "
      "heading of the robot's EXPLORER_POSE (within 1 s of the image) is the hint, its pose "
      "one more start to verify (parameter verify_start), and an image "
      "taken where the robot's odometry says earlier images were taken (within 3 cm, looking "
      "elsewhere, their fixes rejected) is localized together with them: a robot that looks "
      "again after a rejected view gets a multi-view fix."};
  Options o;
  addOptions(app, o);
  CLI11_PARSE(app, argc, argv);

  try {
    if (o.lcm_mode == !o.images.empty()) {
      throw std::invalid_argument(o.lcm_mode ? "--lcm takes no image arguments"
                                             : "give at least one IMAGE, or --lcm");
    }
    if (o.single_views && !o.lcm_mode) throw std::invalid_argument("--single-views needs --lcm");
    if (o.method == "features") return runFeatures(o);
    const localization::LocalizeOptions options = localizeOptions(o);
    const localization::LocalizerParams params =
        o.params_file.empty() ? localization::LocalizerParams{}
                              : localization::readLocalizerParams(o.params_file);
    landmarks::LandmarkMap map = landmarks::loadMap(o.map_file);
    if (!o.calibration_file.empty()) map.calibration = common::loadCalibration(o.calibration_file);
    const localization::MapLocalizer loc(std::move(map), params);
    if (o.lcm_mode) return runLcm(loc, options, o.url, o.prefix, !o.single_views);
    return FileLocalization(loc, o, options).run();
  } catch (const std::exception& e) {
    std::cerr << "tether-localize: " << e.what() << "\n";
    return 1;
  }
}
