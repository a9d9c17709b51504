// tether-map-features: builds the structure-based peer's feature map (issue 28) from the same
// tethered captures tether-learn reads (a session directory or an image folder with poses.csv).
// A program of its own beside tether-learn, not a subcommand of it: the two maps are different
// methods with their own parameters, and either can be built without the other.
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/angle.h"
#include "features/feature_map_builder.h"
#include "features/feature_map_file.h"

using namespace tether;

namespace {

learning::TrainingSet loadCaptures(const std::string& dir) {
  namespace fs = std::filesystem;
  auto progress = [](size_t d, size_t n) {
    if (d == n || d % 200 == 0) std::cerr << "\r  loading " << d << "/" << n << std::flush;
  };
  learning::TrainingSet set = fs::exists(fs::path(dir) / "captures" / "index.csv")
                                  ? learning::loadSessionDir(dir, progress)
                                  : learning::loadImagesDir(dir, progress);
  std::cerr << "\n";
  return set;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-map-features: build a feature map (format tether-feature-map) for the "
      "structure-based peer localizer (tether-localize --method features). Features (SIFT or "
      "ORB) are matched between nearby captures looking the same way and triangulated with "
      "the captures' tethered poses (no structure from motion). Prints progress on stderr and "
      "one JSON object of statistics (images, keypoints, pairs, matches, tracks, points, "
      "the attitude refinement's, seconds, map_bytes) on stdout."};
  std::string input, out;
  features::BuildParams p;
  std::string detector = "sift";
  double hfov_deg = 60.0, turn_deg = 35.0, min_angle_deg = 1.5;
  app.add_option("input", input,
                 "session directory (captures/index.csv) or image folder "
                 "(poses.csv), as tether-learn reads them")
      ->required();
  app.add_option("--out", out, "the map file to write")->required();
  app.add_option("--detector", detector, "sift or orb")->capture_default_str();
  app.add_option("--max-features", p.detector.max_features,
                 "per image, strongest first (0: all for SIFT, 1000 for ORB)")
      ->capture_default_str();
  app.add_option("--contrast-threshold", p.detector.sift_contrast_threshold,
                 "SIFT contrast threshold (OpenCV's default 0.04; lower keeps weaker texture)")
      ->capture_default_str();
  app.add_option("--camera-height", p.mount.height_m,
                 "m, the optical centre above the floor (0: the points' heights are then "
                 "relative to the camera; localization is the same)")
      ->capture_default_str();
  app.add_option("--hfov-deg", hfov_deg,
                 "horizontal field of view when the input states no intrinsics")
      ->capture_default_str();
  app.add_option("--pair-distance", p.pair_max_distance_m,
                 "m: captures at most this far apart are matched")
      ->capture_default_str();
  app.add_option("--pair-turn-deg", turn_deg, "... and turned at most this much")
      ->capture_default_str();
  app.add_option("--pair-neighbours", p.pair_neighbours, "nearest partners per capture")
      ->capture_default_str();
  app.add_option("--ratio", p.ratio, "Lowe's ratio test")->capture_default_str();
  app.add_option("--min-views", p.min_views, "captures a kept point is seen in")
      ->capture_default_str();
  app.add_option("--max-reprojection-px", p.max_reprojection_px,
                 "rms reprojection error a kept point may have")
      ->capture_default_str();
  app.add_option("--min-angle-deg", min_angle_deg, "widest angle between a point's rays")
      ->capture_default_str();
  app.add_option("--attitude-passes", p.attitude_passes,
                 "rounds of refining each capture's camera rotation against the points (a "
                 "rocking robot, a mount known to about 1 degree); 0: the tethered poses as given")
      ->capture_default_str();
  app.add_option("--loose-px", p.loose_px,
                 "px, the first round's epipolar and outlier tests, narrowed to the final ones")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    p.detector.type = features::parseDetectorType(detector);
    p.pair_max_turn_rad = common::deg2rad(turn_deg);
    p.min_angle_rad = common::deg2rad(min_angle_deg);
    const auto t0 = std::chrono::steady_clock::now();
    const learning::TrainingSet set = loadCaptures(input);
    if (set.images.empty()) throw std::runtime_error("'" + input + "' holds no captures");
    landmarks::CameraInfo camera = set.camera;
    if (!camera.valid())
      camera = landmarks::CameraInfo::fromHfov(set.images[0].image.cols, set.images[0].image.rows,
                                               common::deg2rad(hfov_deg));
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    features::BuildStats st;
    const features::FeatureMap map = features::buildFeatureMap(
        set, camera, p, &st, [](const std::string& stage, size_t d, size_t n) {
          std::cerr << "\r  " << stage << " " << d << "/" << n << "        " << std::flush;
          if (d == n) std::cerr << "\n";
        });
    features::saveFeatureMap(map, out);
    const auto bytes = std::filesystem::file_size(out);
    std::cerr << "tether-map-features: " << st.points << " points from " << st.images
              << " captures in " << map.build_seconds << " s (+" << load_s << " s loading), "
              << bytes / 1e6 << " MB -> " << out << "\n";
    nlohmann::json j = {{"images", st.images},
                        {"keypoints", st.keypoints},
                        {"pairs", st.pairs},
                        {"matches", st.matches},
                        {"tracks", st.tracks},
                        {"points", st.points},
                        {"captures_refined", st.captures_refined},
                        {"attitude_correction_deg", st.attitude_correction_deg},
                        {"capture_rms_before_px", st.capture_rms_before_px},
                        {"capture_rms_after_px", st.capture_rms_after_px},
                        {"seconds", map.build_seconds},
                        {"seconds_loading", load_s},
                        {"seconds_detect", st.seconds_detect},
                        {"seconds_match", st.seconds_match},
                        {"seconds_triangulate", st.seconds_triangulate},
                        {"map_bytes", bytes},
                        {"detector", detector}};
    std::cout << j.dump() << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tether-map-features: " << e.what() << "\n";
    return 1;
  }
}
