// The distinctiveness test of bootstrap candidates (feature_distinctiveness.h): a patch of a
// tiled texture recurs elsewhere in its image, a patch of an unstructured one does not.
#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "learning/feature_distinctiveness.h"

using tether::learning::selfSimilarity;

namespace {

cv::Mat noiseImage(int w, int h, uint32_t seed) {
  cv::Mat img(h, w, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grey(0, 255);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.at<uint8_t>(y, x) = static_cast<uint8_t>(grey(rng));
  cv::GaussianBlur(img, img, cv::Size(0, 0), 1.0);
  return img;
}

}  // namespace

TEST_CASE("a patch of a tiled texture is found again, one of noise is not", "[distinctiveness]") {
  const cv::Mat tile = noiseImage(40, 40, 3);
  cv::Mat tiled;
  cv::repeat(tile, 6, 8, tiled);  // 320 x 240, period 40 px
  const double periodic = selfSimilarity(tiled, {100.0, 100.0}, 8, 16);
  CHECK(periodic > 0.99);
  const cv::Mat noise = noiseImage(320, 240, 4);
  const double unique = selfSimilarity(noise, {100.0, 100.0}, 8, 16);
  CHECK(unique < 0.6);
  // Only the surroundings beyond the exclusion count: the peak at the patch itself does not.
  CHECK(selfSimilarity(noise, {160.0, 120.0}, 8, 16) < 0.6);
}

TEST_CASE("a patch that does not fit in the image has no self-similarity", "[distinctiveness]") {
  const cv::Mat noise = noiseImage(64, 48, 5);
  CHECK(selfSimilarity(noise, {3.0, 20.0}, 8, 16) == -1.0);
  CHECK(selfSimilarity(noise, {32.0, 45.0}, 8, 16) == -1.0);
  // An exclusion covering the whole image leaves nothing to compare with.
  CHECK(selfSimilarity(noise, {32.0, 24.0}, 8, 100) == -1.0);
}
