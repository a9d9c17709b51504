#include <catch2/catch.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "landmarks/attention.h"
#include "localization/image_texture.h"

using namespace tether::landmarks;
using namespace tether::localization;

namespace {

double fractionOf(const cv::Mat& gray, double min_gradient) {
  return texturedFraction(edgeMap(gray, AttentionParams{}), min_gradient);
}

// Left half `left`, right half `right`: one vertical step edge.
cv::Mat stepImage(int left, int right) {
  cv::Mat img(240, 320, CV_8UC1, cv::Scalar(left));
  img.colRange(160, 320).setTo(cv::Scalar(right));
  return img;
}

}  // namespace

TEST_CASE("a blank surface has no pixels on an edge, a textured one many", "[texture]") {
  cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(200));
  cv::Mat noise(blank.size(), CV_8UC1);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 2);  // the renderer's sensor noise
  blank += noise;
  CHECK(fractionOf(blank, 0.15) < 0.001);

  cv::Mat board(240, 320, CV_8UC1);
  for (int r = 0; r < board.rows; ++r)
    for (int c = 0; c < board.cols; ++c)
      board.at<uint8_t>(r, c) = (((r / 16) + (c / 16)) % 2) ? 180 : 80;
  const double f = fractionOf(board, 0.15);
  // Edges every 16 px, each a few px wide after the presmoothing, in both directions.
  CHECK(f > 0.15);
  CHECK(f < 0.6);
}

TEST_CASE("the gradient threshold separates a faint step from a visible one", "[texture]") {
  // Sobel of a step of h (image scaled to [0, 1]) after the sigma-1 presmoothing peaks near
  // 2.7 h: 0.15 is a step of about 14 grey levels.
  const double faint = fractionOf(stepImage(120, 128), 0.15);
  const double visible = fractionOf(stepImage(120, 140), 0.15);
  CHECK(faint == 0.0);
  // One edge column or two of 320, over every row.
  CHECK(visible > 0.9 / 320);
  CHECK(visible < 4.0 / 320);
  // A lower threshold counts the faint one too.
  CHECK(fractionOf(stepImage(120, 128), 0.05) > 0.9 / 320);
}

TEST_CASE("texturedFraction refuses an empty map and a negative threshold", "[texture]") {
  CHECK_THROWS_AS(texturedFraction(cv::Mat(), 0.1), std::invalid_argument);
  CHECK_THROWS_AS(texturedFraction(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 0.1),
                  std::invalid_argument);
  CHECK_THROWS_AS(texturedFraction(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0)), -0.1),
                  std::invalid_argument);
}

TEST_CASE("the edge density from an edge map is the attention operator's", "[texture][attention]") {
  cv::Mat img(120, 160, CV_8UC1);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  const AttentionParams p;
  const cv::Mat a = edgeDensity(img, p), b = densityOfEdges(edgeMap(img, p), p);
  CHECK(cv::norm(a, b, cv::NORM_INF) == 0.0);
  CHECK_THROWS_AS(densityOfEdges(img, p), std::invalid_argument);  // 8-bit, not an edge map
}
