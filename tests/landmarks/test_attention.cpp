#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "landmarks/attention.h"

using namespace tether::landmarks;

namespace {

cv::Mat gaussianBumps(const std::vector<std::array<double, 3>>& bumps, double sigma) {
  cv::Mat d(240, 320, CV_32F, cv::Scalar(0));
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      double v = 0.0;
      for (const auto& b : bumps)
        v += b[2] *
             std::exp(-((c - b[0]) * (c - b[0]) + (r - b[1]) * (r - b[1])) / (2 * sigma * sigma));
      d.at<float>(r, c) = static_cast<float>(v);
    }
  return d;
}

// A flat grey image with checkerboard squares (4 px cells) of the given contrast at `centres`.
cv::Mat texturedSquares(const std::vector<cv::Point>& centres, int contrast) {
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(128));
  for (const auto& c : centres)
    for (int r = -10; r < 10; ++r)
      for (int k = -10; k < 10; ++k)
        img.at<uint8_t>(c.y + r, c.x + k) = static_cast<uint8_t>(
            128 + ((((r + 10) / 4 + (k + 10) / 4) % 2) ? contrast : -contrast));
  return img;
}

}  // namespace

TEST_CASE("attention finds the maxima of a synthetic edge-density image", "[attention]") {
  AttentionParams p;
  // Three strong bumps with sub-pixel centres, one weak bump under mean + 1 sigma.
  const cv::Mat d = gaussianBumps(
      {{{60.3, 50.0, 1.0}}, {{200.0, 120.6, 0.8}}, {{250.0, 190.0, 0.6}}, {{120.0, 180.0, 0.03}}},
      6.0);
  const auto c = densityMaxima(d, p);
  REQUIRE(c.size() == 3);
  // Strongest first, at the bump centres to a fraction of a pixel.
  CHECK(c[0].uv.x() == Approx(60.3).margin(0.15));
  CHECK(c[0].uv.y() == Approx(50.0).margin(0.15));
  CHECK(c[1].uv.x() == Approx(200.0).margin(0.15));
  CHECK(c[1].uv.y() == Approx(120.6).margin(0.15));
  CHECK(c[2].uv.x() == Approx(250.0).margin(0.15));
  CHECK(c[2].uv.y() == Approx(190.0).margin(0.15));
  CHECK(c[0].density > c[1].density);
  CHECK(c[1].density > c[2].density);

  SECTION("the threshold follows t") {
    AttentionParams low = p;
    low.threshold_sigmas = 0.2;  // a level under the weak bump (but above the flat zero floor)
    CHECK(densityMaxima(d, low).size() == 4);
  }
  SECTION("nearby maxima collapse to the stronger one") {
    const cv::Mat two =
        gaussianBumps({{{100, 100, 1.0}}, {{105, 100, 0.9}}, {{250, 60, 1.0}}}, 2.0);
    AttentionParams q = p;
    q.min_separation_px = 8.0;
    const auto cc = densityMaxima(two, q);
    REQUIRE(cc.size() == 2);
    // The stronger of the close pair survives (ties with the far one are broken by density).
    bool found_left = false;
    for (const auto& k : cc)
      found_left = found_left || (k.uv - Eigen::Vector2d(100, 100)).norm() < 1.0;
    CHECK(found_left);
  }
  SECTION("no candidate in the border band") {
    const cv::Mat edge = gaussianBumps({{{6, 120, 1.0}}, {{160, 120, 1.0}}}, 3.0);
    const auto cc = densityMaxima(edge, p);
    REQUIRE(cc.size() == 1);
    CHECK(cc[0].uv.x() == Approx(160).margin(0.2));
  }
}

TEST_CASE("the attention operator picks textured regions of an image", "[attention]") {
  const std::vector<cv::Point> centres = {{70, 60}, {230, 80}, {150, 180}};
  const cv::Mat img = texturedSquares(centres, 40);
  const auto c = detectCandidates(img, AttentionParams{});
  REQUIRE(c.size() == 3);
  for (const auto& centre : centres) {
    double best = 1e9;
    for (const auto& k : c)
      best = std::min(best, (k.uv - Eigen::Vector2d(centre.x, centre.y)).norm());
    CHECK(best < 2.0);
  }
}

TEST_CASE("weak edges count: a faint texture is found", "[attention]") {
  // Contrast of 3 grey levels: no hard edge threshold may remove it.
  const cv::Mat img = texturedSquares({{160, 120}}, 3);
  const cv::Mat e = edgeMap(img, AttentionParams{});
  CHECK(e.at<float>(120, 150) > 0.0f);
  const auto c = detectCandidates(img, AttentionParams{});
  REQUIRE(c.size() == 1);
  CHECK((c[0].uv - Eigen::Vector2d(160, 120)).norm() < 2.0);
}

TEST_CASE("attention parameters are validated", "[attention]") {
  AttentionParams p;
  p.density_radius_px = 0.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("density_radius_px"));
  CHECK_THROWS_AS(detectCandidates(cv::Mat(), AttentionParams{}), std::invalid_argument);
}
