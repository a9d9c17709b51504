#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <random>

#include "features/feature_map_file.h"

using namespace tether;
using features::FeatureMapFileError;

namespace {

features::FeatureMap sampleMap() {
  features::FeatureMap m;
  m.camera = landmarks::CameraInfo::fromHfov(320, 240, 1.047);
  m.mount = {0.35, 0.01};
  m.detector.sift_contrast_threshold = 0.02;
  m.build_seconds = 12.5;
  m.training_images = 40;
  std::mt19937 rng(2);
  m.descriptors.create(5, 128, CV_8U);
  cv::randu(m.descriptors, 0, 256);
  for (int i = 0; i < 5; ++i)
    m.points.push_back({Eigen::Vector3d(0.1 * i, 1.0, 0.5), 0.2 * i, 3 + i, 0.4});
  return m;
}

std::string errorOf(const std::vector<uint8_t>& bytes) {
  try {
    features::parseFeatureMap(bytes, "m.tfm");
  } catch (const FeatureMapFileError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a feature map survives the file round trip", "[features]") {
  const auto m = sampleMap();
  const auto dir = std::filesystem::temp_directory_path() / "tether_test_feature_map";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "m.tfm").string();
  features::saveFeatureMap(m, file);
  const auto r = features::loadFeatureMap(file);
  CHECK(r.camera.width == 320);
  CHECK(r.camera.fx == m.camera.fx);
  CHECK(r.mount.height_m == 0.35);
  CHECK(r.mount.tilt_rad == 0.01);
  CHECK(r.detector.type == features::DetectorType::kSift);
  CHECK(r.detector.sift_contrast_threshold == 0.02);
  CHECK(r.build_seconds == 12.5);
  CHECK(r.training_images == 40);
  REQUIRE(r.points.size() == 5);
  for (int i = 0; i < 5; ++i) {
    CHECK(r.points[i].position == m.points[i].position);
    CHECK(r.points[i].views == m.points[i].views);
    CHECK(r.points[i].view_heading == m.points[i].view_heading);
  }
  CHECK(cv::norm(r.descriptors, m.descriptors, cv::NORM_L1) == 0.0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("bad feature map files are rejected naming file, field and value", "[features]") {
  const auto good = features::serializeFeatureMap(sampleMap());
  CHECK(errorOf(good).empty());

  auto b = good;
  b[0] = 'X';
  CHECK_THAT(errorOf(b), Catch::Contains("m.tfm") && Catch::Contains("not a tether-feature-map"));

  b = good;
  b[19] = 7;  // version
  CHECK_THAT(errorOf(b), Catch::Contains("'version' = 7"));

  b = good;
  b.resize(b.size() - 10);
  CHECK_THAT(errorOf(b), Catch::Contains("payload_size") && Catch::Contains("truncated"));

  // A payload size that wraps round to the 4 checksum bytes when 4 is added.
  b = good;
  b.resize(19 + 4 + 4 + 8);
  for (int k = 0; k < 8; ++k) b[27 + k] = k == 0 ? 0xfc : 0xff;
  CHECK_THAT(errorOf(b), Catch::Contains("payload_size") && Catch::Contains("truncated"));

  // The first point's x (after the fixed part of the payload) set to NaN.
  const size_t header = 19 + 4 + 4 + 8;
  const size_t fixed = 2 * 4 + 4 * 8 + 2 * 8 + 2 * 4 + 3 * 8 + 4 + 8 + 4 + 4 + 4;
  b = good;
  const double nan = std::nan("");
  std::memcpy(&b[header + fixed], &nan, 8);
  CHECK_THAT(errorOf(b), Catch::Contains("point 0") && Catch::Contains("'x'") &&
                             Catch::Contains("not a finite number"));

  // views = 1 in point 0 (after x, y, z, view_heading).
  b = good;
  b[header + fixed + 32] = 1;
  CHECK_THAT(errorOf(b), Catch::Contains("'views' = 1, expected 2.."));

  // Detector type 5.
  b = good;
  b[header + 2 * 4 + 4 * 8 + 2 * 8] = 5;
  CHECK_THAT(errorOf(b), Catch::Contains("'detector.type' = 5"));

  // One flipped descriptor byte: only the checksum notices.
  b = good;
  b[header + fixed + 5 * 8 + 4 + 3] ^= 0x55;
  CHECK_THAT(errorOf(b), Catch::Contains("checksum mismatch"));

  CHECK_THROWS_AS(features::loadFeatureMap("/nonexistent/m.tfm"), FeatureMapFileError);
  auto bad = sampleMap();
  bad.points[2].position.y() = std::nan("");
  CHECK_THROWS_AS(features::serializeFeatureMap(bad), FeatureMapFileError);
}
