#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/image_codec.h"

using namespace tether::common;

namespace {
cv::Mat testImage() {
  cv::Mat img(240, 320, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.at<uint8_t>(r, c) = static_cast<uint8_t>((r * 3 + c * 7) % 256);
  cv::circle(img, {160, 120}, 40, cv::Scalar(255), -1);
  return img;
}
}  // namespace

TEST_CASE("image codec round trips every encoding", "[image_codec]") {
  const cv::Mat img = testImage();
  for (int8_t enc : {tether::image_t::GRAY8, tether::image_t::PNG}) {
    const tether::image_t msg = encodeImage(img, enc, 123, {300, 300, 160, 120}, 0.25, 7);
    CHECK(msg.width == 320);
    CHECK(msg.fx == 300);
    CHECK(msg.request_id == 7);
    const cv::Mat back = decodeImage(msg);
    CHECK(cv::norm(back, img, cv::NORM_INF) == 0.0);  // lossless
  }
  const tether::image_t jpg = encodeImage(img, tether::image_t::JPEG, 1, {}, 0.0, -1, 95);
  const cv::Mat back = decodeImage(jpg);
  REQUIRE(back.size() == img.size());
  // Lossy, but close: mean absolute error of a few grey levels.
  CHECK(cv::norm(back, img, cv::NORM_L1) / img.total() < 6.0);
}

TEST_CASE("truncated or mislabelled image payloads are rejected", "[image_codec]") {
  const cv::Mat img = testImage();
  tether::image_t png = encodeImage(img, tether::image_t::PNG, 0);
  SECTION("truncated PNG") {
    png.data.resize(png.data.size() / 2);
    png.size = static_cast<int32_t>(png.data.size());
    CHECK_THROWS_AS(decodeImage(png), ImageCodecError);
  }
  SECTION("PNG labelled as JPEG") {
    png.encoding = tether::image_t::JPEG;
    CHECK_THROWS_WITH(decodeImage(png), Catch::Contains("not a JPEG"));
  }
  SECTION("size field disagrees") {
    png.size += 1;
    CHECK_THROWS_AS(decodeImage(png), ImageCodecError);
  }
  SECTION("wrong stated dimensions") {
    png.width = 100;
    CHECK_THROWS_WITH(decodeImage(png), Catch::Contains("decodes to 320x240"));
  }
  SECTION("a JPEG header declaring another size than the message") {
    tether::image_t jpeg = encodeImage(img, tether::image_t::JPEG, 0);
    // The frame header (SOF0, FF C0): length (2), precision (1), height (2), width (2).
    size_t sof = 2;
    while (!(jpeg.data[sof] == 0xFF && jpeg.data[sof + 1] == 0xC0))
      sof += 2 + ((jpeg.data[sof + 2] << 8) | jpeg.data[sof + 3]);
    for (int k : {5, 7}) {  // 30000 x 30000: the decoder would allocate 900 MB
      jpeg.data[sof + k] = 30000 >> 8;
      jpeg.data[sof + k + 1] = 30000 & 0xff;
    }
    CHECK_THROWS_WITH(decodeImage(jpeg), Catch::Contains("decodes to 30000x30000"));
    jpeg.width = jpeg.height = 30000;
    CHECK_THROWS_WITH(decodeImage(jpeg), Catch::Contains("pixels"));
    jpeg.width = 1 << 14;
    jpeg.height = 1 << 11;  // within the limit, but not what the header says
    CHECK_THROWS_WITH(decodeImage(jpeg), Catch::Contains("decodes to 30000x30000"));
  }
  SECTION("short raw gray8") {
    tether::image_t raw = encodeImage(img, tether::image_t::GRAY8, 0);
    raw.data.pop_back();
    raw.size = static_cast<int32_t>(raw.data.size());
    CHECK_THROWS_AS(decodeImage(raw), ImageCodecError);
  }
}

TEST_CASE("a camera's own JPEG bytes go into a message as they are", "[image_codec]") {
  const cv::Mat img = testImage();
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", img, bytes, {cv::IMWRITE_JPEG_QUALITY, 60});
  const tether::image_t msg =
      jpegImageMessage(bytes, img.cols, img.rows, 42, {300, 301, 159.5, 119.5}, 0.25, 7);
  CHECK(static_cast<int>(msg.encoding) == static_cast<int>(tether::image_t::JPEG));
  CHECK(msg.data == bytes);
  CHECK(msg.fy == 301);
  CHECK(msg.request_id == 7);
  CHECK(cv::norm(decodeImage(msg), cv::imdecode(bytes, cv::IMREAD_GRAYSCALE), cv::NORM_INF) == 0);
  std::vector<uint8_t> png;
  cv::imencode(".png", img, png);
  CHECK_THROWS_AS(jpegImageMessage(png, img.cols, img.rows, 0), ImageCodecError);
}
