#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/angle.h"
#include "landmarks/map_file.h"

using namespace tether::landmarks;

namespace {

constexpr double kMarker = 12345.6789;  // a weight value to find in the serialized bytes

LandmarkMap sampleMap() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LandmarkMap map;
  map.camera = CameraInfo::fromHfov(320, 240, tether::common::deg2rad(60));
  map.tracking.patch_half = 6;
  for (int h = 0; h < 2; ++h) {
    HeadingMap hm;
    hm.heading_id = h;
    hm.reference_theta = h * tether::common::kPi / 2;
    hm.bounds = {0.0, 2.0, -1.0, 1.0};
    hm.training_images = 100 + h;
    for (int l = 0; l < 3; ++l) {
      LandmarkModel m;
      m.id = 10 * h + l;
      const int n = 5 + l;
      Eigen::MatrixXd X(n, 2), W(n, 2);
      for (int i = 0; i < n; ++i) {
        X.row(i) << u(rng) + 1.0, u(rng);
        W.row(i) << 50 * u(rng), 50 * u(rng);
      }
      if (h == 1 && l == 2) W(1, 1) = kMarker;
      Eigen::VectorXd b(2);
      b << 160 + u(rng), 120 + u(rng);
      m.rbf = RbfModel::fromParts(X, W, b, 0.4 + 0.1 * l, 1e-3 * (l + 1));
      m.observation_count = n + 2;
      m.prototype_uv = {100.25 + l, 80.5};
      m.reference_theta = hm.reference_theta;
      m.camera = map.camera;
      m.cv_covariance << 0.5 + l, 0.1, 0.1, 0.7;
      for (int t = 0; t < 2 + l; ++t) {
        LandmarkTemplate tp;
        tp.x = u(rng);
        tp.y = u(rng);
        tp.theta = hm.reference_theta + 0.01 * t;
        tp.uv = {150.0 + t, 100.0 - t};
        tp.patch.create(13, 13, CV_8UC1);
        cv::randu(tp.patch, 0, 256);
        m.templates.push_back(tp);
      }
      hm.landmarks.push_back(m);
    }
    map.headings.push_back(hm);
  }
  return map;
}

size_t findDouble(const std::vector<uint8_t>& b, double v) {
  uint8_t pat[8];
  std::memcpy(pat, &v, 8);  // the format is little-endian, as is this machine
  for (size_t i = 0; i + 8 <= b.size(); ++i)
    if (std::memcmp(b.data() + i, pat, 8) == 0) return i;
  FAIL("marker not found");
  return 0;
}

void fixChecksum(std::vector<uint8_t>* b) {
  const uint32_t c = crc32(b->data() + 36, b->size() - 40);
  for (int i = 0; i < 4; ++i) (*b)[b->size() - 4 + i] = static_cast<uint8_t>(c >> (8 * i));
}

}  // namespace

TEST_CASE("map save/load round trip", "[map_file]") {
  const LandmarkMap map = sampleMap();
  const auto file = std::filesystem::temp_directory_path() / "tether_test_map_roundtrip.tlm";
  saveMap(map, file.string());
  const LandmarkMap back = loadMap(file.string());
  std::filesystem::remove(file);

  CHECK(back.camera.width == 320);
  CHECK(back.camera.fx == map.camera.fx);
  CHECK(back.camera.cy == map.camera.cy);
  CHECK(back.tracking.patch_half == 6);
  CHECK(back.attention.density_radius_px == map.attention.density_radius_px);
  REQUIRE(back.headings.size() == 2);
  for (size_t h = 0; h < 2; ++h) {
    const HeadingMap &a = map.headings[h], &b = back.headings[h];
    CHECK(b.heading_id == a.heading_id);
    CHECK(b.reference_theta == a.reference_theta);
    CHECK(b.bounds.y_min == a.bounds.y_min);
    CHECK(b.training_images == a.training_images);
    REQUIRE(b.landmarks.size() == a.landmarks.size());
    for (size_t l = 0; l < a.landmarks.size(); ++l) {
      const LandmarkModel &x = a.landmarks[l], &y = b.landmarks[l];
      CHECK(y.id == x.id);
      CHECK(y.observation_count == x.observation_count);
      CHECK(y.prototype_uv == x.prototype_uv);
      CHECK(y.rbf.centres() == x.rbf.centres());
      CHECK(y.rbf.weights() == x.rbf.weights());
      CHECK(y.rbf.bias() == x.rbf.bias());
      CHECK(y.rbf.sigma() == x.rbf.sigma());
      CHECK(y.rbf.lambda() == x.rbf.lambda());
      CHECK(y.cv_covariance == x.cv_covariance);
      REQUIRE(y.templates.size() == x.templates.size());
      for (size_t t = 0; t < x.templates.size(); ++t) {
        CHECK(y.templates[t].theta == x.templates[t].theta);
        CHECK(y.templates[t].uv == x.templates[t].uv);
        CHECK(cv::norm(y.templates[t].patch, x.templates[t].patch, cv::NORM_INF) == 0.0);
      }
      // The loaded model predicts exactly as the saved one, heading correction included.
      CHECK(y.predict(0.3, 0.2, y.reference_theta + 0.05, nullptr) ==
            x.predict(0.3, 0.2, x.reference_theta + 0.05, nullptr));
    }
  }
  CHECK(back.nearestHeading(1.4)->heading_id == 1);
  CHECK(back.landmarkCount() == 6);
}

TEST_CASE("a corrupted or truncated map gives a clear error", "[map_file]") {
  const std::vector<uint8_t> good = serializeMap(sampleMap());
  REQUIRE_NOTHROW(parseMap(good, "good.tlm"));

  SECTION("truncated in the payload") {
    for (size_t keep : {good.size() - 1, good.size() / 2, size_t(40)}) {
      std::vector<uint8_t> b(good.begin(), good.begin() + keep);
      CHECK_THROWS_WITH(parseMap(b, "cut.tlm"),
                        Catch::Contains("cut.tlm") && Catch::Contains("truncated"));
    }
  }
  SECTION("truncated in the header") {
    std::vector<uint8_t> b(good.begin(), good.begin() + 26);
    CHECK_THROWS_WITH(parseMap(b, "cut.tlm"), Catch::Contains("truncated"));
  }
  SECTION("not a map file") {
    std::vector<uint8_t> b = good;
    b[0] = 'X';
    CHECK_THROWS_WITH(parseMap(b, "x.tlm"), Catch::Contains("not a tether-landmark-map file"));
  }
  SECTION("wrong version") {
    std::vector<uint8_t> b = good;
    b[20] = 7;  // the u32 after the magic line
    CHECK_THROWS_WITH(parseMap(b, "v.tlm"),
                      Catch::Contains("format version 7") && Catch::Contains("version 1"));
  }
  SECTION("NaN in a weight") {
    std::vector<uint8_t> b = good;
    const double nan = std::nan("");
    std::memcpy(b.data() + findDouble(b, kMarker), &nan, 8);
    fixChecksum(&b);  // a structurally valid file that lies: the value check must catch it
    CHECK_THROWS_WITH(parseMap(b, "nan.tlm"), Catch::Contains("heading 1 landmark #2") &&
                                                  Catch::Contains("'weights'") &&
                                                  Catch::Contains("not a finite number"));
  }
  SECTION("sizes that disagree") {
    // The landmark's centre count sits 8 bytes after C (4 doubles) ... find it via its bias.
    std::vector<uint8_t> b = good;
    const LandmarkMap m = sampleMap();
    const size_t bias = findDouble(b, m.headings[1].landmarks[2].rbf.bias()(0));
    const size_t count = bias - 12;  // u32 centre_count, u32 input_dim, u32 output_dim, bias
    REQUIRE(b[count] == 7);          // 7 centres
    b[count] = 6;
    fixChecksum(&b);
    CHECK_THROWS_AS(parseMap(b, "sizes.tlm"), MapFileError);
    b[count] = 7;
    b[count + 4] = 3;  // input_dim
    fixChecksum(&b);
    CHECK_THROWS_WITH(parseMap(b, "dim.tlm"), Catch::Contains("input_dim/output_dim"));
  }
  SECTION("a flipped pixel fails the checksum") {
    std::vector<uint8_t> b = good;
    b[b.size() - 10] ^= 0x40;
    CHECK_THROWS_WITH(parseMap(b, "flip.tlm"), Catch::Contains("checksum mismatch"));
  }
  SECTION("trailing bytes") {
    std::vector<uint8_t> b = good;
    b.push_back(0);
    CHECK_THROWS_WITH(parseMap(b, "tail.tlm"), Catch::Contains("unexpected bytes"));
  }
  SECTION("a missing file") {
    CHECK_THROWS_WITH(loadMap("/nonexistent/dir/map.tlm"), Catch::Contains("cannot be opened"));
  }
}

TEST_CASE("an invalid map is never written", "[map_file]") {
  LandmarkMap map = sampleMap();
  map.headings[0].landmarks[1].cv_covariance(0, 0) = std::nan("");
  CHECK_THROWS_WITH(serializeMap(map), Catch::Contains("non-finite"));
  map = sampleMap();
  map.headings[0].landmarks[0].templates[0].patch = cv::Mat(5, 5, CV_8UC1, cv::Scalar(0));
  CHECK_THROWS_WITH(serializeMap(map), Catch::Contains("13x13"));
}

TEST_CASE("the map records the calibration it was learned with", "[landmarks][mapfile]") {
  LandmarkMap map = sampleMap();
  tether::common::CameraCalibration c;
  c.width = 320;
  c.height = 240;
  c.intrinsics = {277.3, 277.0, 171.2, 117.4};
  c.distortion = {-0.266, -0.039, 0.0018, -0.0003, 0.238};
  c.rms_px = 0.13;
  c.views = 24;
  c.source = "tether-calibrate-camera boards/ (9x6 board, 24 of 25 images)";
  map.calibration = c;
  const LandmarkMap back = parseMap(serializeMap(map), "cal.tlm");
  REQUIRE(back.calibration);
  CHECK(back.calibration->intrinsics.cx == c.intrinsics.cx);
  CHECK(back.calibration->distortion == c.distortion);
  CHECK(back.calibration->views == 24);
  CHECK(back.calibration->source == c.source);
  CHECK_FALSE(parseMap(serializeMap(sampleMap()), "none.tlm").calibration);

  // A calibration of another size than the map's camera is refused on both sides.
  map.calibration->width = 640;
  CHECK_THROWS_AS(serializeMap(map), MapFileError);
  map.calibration->width = 320;
  std::vector<uint8_t> b = serializeMap(map);
  b[36 + 40 + 4] = 0x80;  // calibration.width, after the camera block and the presence flag
  fixChecksum(&b);
  CHECK_THROWS_WITH(parseMap(b, "w.tlm"), Catch::Contains("calibration.width"));
}

TEST_CASE("version 1 map files (before calibrations) still load", "[landmarks][mapfile]") {
  // Version 1's layout is version 2's without the calibration's presence flag, which follows
  // the camera block (i32 width, height, f64 fx, fy, cx, cy: 40 bytes) at the payload's start.
  const LandmarkMap map = sampleMap();
  const std::vector<uint8_t> v2 = serializeMap(map);
  std::vector<uint8_t> v1(v2.begin(), v2.begin() + 36);
  v1[20] = 1;  // version
  const uint64_t payload = v2.size() - 40 - 4;
  for (int i = 0; i < 8; ++i) v1[28 + i] = static_cast<uint8_t>(payload >> (8 * i));
  v1.insert(v1.end(), v2.begin() + 36, v2.begin() + 36 + 40);
  v1.insert(v1.end(), v2.begin() + 36 + 44, v2.end() - 4);
  v1.resize(v1.size() + 4);
  fixChecksum(&v1);
  const LandmarkMap back = parseMap(v1, "old.tlm");
  CHECK_FALSE(back.calibration);
  CHECK(back.landmarkCount() == map.landmarkCount());
  CHECK(back.camera.fx == map.camera.fx);
  CHECK(back.headings[1].landmarks[2].rbf.weights()(1, 1) == kMarker);
}
