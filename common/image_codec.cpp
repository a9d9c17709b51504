#include "common/image_codec.h"

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

namespace tether::common {

tether::image_t encodeImage(const cv::Mat& gray, int8_t encoding, int64_t utime,
                            const CameraIntrinsics& k, double pan, int64_t request_id,
                            int jpeg_quality) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw ImageCodecError("encodeImage: expected a non-empty 8-bit single-channel image");
  }
  tether::image_t msg;
  msg.utime = utime;
  msg.request_id = request_id;
  msg.width = gray.cols;
  msg.height = gray.rows;
  msg.encoding = encoding;
  msg.pan = pan;
  msg.fx = k.fx;
  msg.fy = k.fy;
  msg.cx = k.cx;
  msg.cy = k.cy;
  switch (encoding) {
    case tether::image_t::GRAY8: {
      const cv::Mat c = gray.isContinuous() ? gray : gray.clone();
      msg.data.assign(c.data, c.data + c.total());
      break;
    }
    case tether::image_t::PNG:
      // Level 1: images are big and frequent; speed matters more than a few percent of size.
      cv::imencode(".png", gray, msg.data, {cv::IMWRITE_PNG_COMPRESSION, 1});
      break;
    case tether::image_t::JPEG:
      cv::imencode(".jpg", gray, msg.data, {cv::IMWRITE_JPEG_QUALITY, jpeg_quality});
      break;
    default:
      throw ImageCodecError("encodeImage: unknown encoding code " + std::to_string(encoding));
  }
  msg.size = static_cast<int32_t>(msg.data.size());
  return msg;
}

tether::image_t jpegImageMessage(const std::vector<uint8_t>& jpeg, int width, int height,
                                 int64_t utime, const CameraIntrinsics& k, double pan,
                                 int64_t request_id) {
  if (jpeg.size() < 2 || jpeg[0] != 0xFF || jpeg[1] != 0xD8) {
    throw ImageCodecError("jpegImageMessage: the bytes are not a JPEG file");
  }
  tether::image_t msg;
  msg.utime = utime;
  msg.request_id = request_id;
  msg.width = width;
  msg.height = height;
  msg.encoding = tether::image_t::JPEG;
  msg.pan = pan;
  msg.fx = k.fx;
  msg.fy = k.fy;
  msg.cx = k.cx;
  msg.cy = k.cy;
  msg.data = jpeg;
  msg.size = static_cast<int32_t>(msg.data.size());
  return msg;
}

namespace {
bool hasSignature(const std::vector<uint8_t>& d, std::initializer_list<uint8_t> sig) {
  if (d.size() < sig.size()) return false;
  std::size_t i = 0;
  for (uint8_t b : sig) {
    if (d[i++] != b) return false;
  }
  return true;
}

uint32_t bigEndian(const std::vector<uint8_t>& d, std::size_t at, int bytes) {
  uint32_t v = 0;
  for (int k = 0; k < bytes; ++k) v = (v << 8) | d[at + k];
  return v;
}

// The width and height a PNG or JPEG header declares, read before decoding: the decoder
// allocates the picture its header declares, so a forged header of a few hundred bytes could
// otherwise cost gigabytes and a minute. nullopt when there is no such header where the format
// puts it.
std::optional<cv::Size> declaredSize(const std::vector<uint8_t>& d, int8_t encoding) {
  if (encoding == tether::image_t::PNG) {
    // Signature (8), then the IHDR chunk first: length (4), type (4), width (4), height (4).
    if (d.size() < 24 || std::memcmp(&d[12], "IHDR", 4) != 0) return std::nullopt;
    return cv::Size(static_cast<int>(bigEndian(d, 16, 4) & 0x7fffffff),
                    static_cast<int>(bigEndian(d, 20, 4) & 0x7fffffff));
  }
  // JPEG: segments after SOI up to the frame header (SOF0..SOF15 but DHT, JPG and DAC), which
  // holds precision (1), height (2), width (2).
  std::size_t i = 2;
  while (i + 4 <= d.size()) {
    if (d[i] != 0xFF) return std::nullopt;
    const uint8_t marker = d[i + 1];
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      if (i + 9 > d.size()) return std::nullopt;
      return cv::Size(static_cast<int>(bigEndian(d, i + 7, 2)),
                      static_cast<int>(bigEndian(d, i + 5, 2)));
    }
    const uint32_t length = bigEndian(d, i + 2, 2);
    if (length < 2) return std::nullopt;
    i += 2 + length;
  }
  return std::nullopt;
}
}  // namespace

cv::Mat decodeImage(const tether::image_t& msg) {
  const std::string what = std::string("image ") + std::to_string(msg.width) + "x" +
                           std::to_string(msg.height) + " " + encodingName(msg.encoding);
  if (msg.width <= 0 || msg.height <= 0) throw ImageCodecError(what + ": non-positive size");
  if (static_cast<int64_t>(msg.width) * msg.height > kMaxImagePixels) {
    throw ImageCodecError(what + ": more than " + std::to_string(kMaxImagePixels) + " pixels");
  }
  if (msg.size != static_cast<int32_t>(msg.data.size())) {
    throw ImageCodecError(what + ": size field " + std::to_string(msg.size) + " but " +
                          std::to_string(msg.data.size()) + " data bytes");
  }
  cv::Mat out;
  switch (msg.encoding) {
    case tether::image_t::GRAY8: {
      const std::size_t need = static_cast<std::size_t>(msg.width) * msg.height;
      if (msg.data.size() != need) {
        throw ImageCodecError(what + ": expected " + std::to_string(need) + " bytes, got " +
                              std::to_string(msg.data.size()));
      }
      out = cv::Mat(msg.height, msg.width, CV_8UC1, const_cast<uint8_t*>(msg.data.data())).clone();
      return out;
    }
    case tether::image_t::PNG:
      if (!hasSignature(msg.data, {0x89, 'P', 'N', 'G'}))
        throw ImageCodecError(what + ": not a PNG payload");
      break;
    case tether::image_t::JPEG:
      if (!hasSignature(msg.data, {0xFF, 0xD8}))
        throw ImageCodecError(what + ": not a JPEG payload");
      break;
    default:
      throw ImageCodecError("image: unknown encoding code " + std::to_string(msg.encoding));
  }
  const std::optional<cv::Size> declared = declaredSize(msg.data, msg.encoding);
  if (!declared) throw ImageCodecError(what + ": payload has no readable image header");
  if (*declared != cv::Size(msg.width, msg.height)) {
    throw ImageCodecError(what + ": payload decodes to " + std::to_string(declared->width) + "x" +
                          std::to_string(declared->height) + " (its header says)");
  }
  try {
    out = cv::imdecode(msg.data, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw ImageCodecError(what + ": payload cannot be decoded: " + e.what());
  }
  if (out.empty()) throw ImageCodecError(what + ": payload is truncated or corrupt");
  if (out.channels() == 3) cv::cvtColor(out, out, cv::COLOR_BGR2GRAY);
  if (out.type() != CV_8UC1) throw ImageCodecError(what + ": payload is not 8-bit grey");
  if (out.cols != msg.width || out.rows != msg.height) {
    throw ImageCodecError(what + ": payload decodes to " + std::to_string(out.cols) + "x" +
                          std::to_string(out.rows));
  }
  return out;
}

const char* encodingName(int8_t encoding) {
  switch (encoding) {
    case tether::image_t::GRAY8:
      return "gray8";
    case tether::image_t::PNG:
      return "png";
    case tether::image_t::JPEG:
      return "jpeg";
    default:
      return "unknown";
  }
}

int8_t encodingFromName(const std::string& name) {
  if (name == "gray8") return tether::image_t::GRAY8;
  if (name == "png") return tether::image_t::PNG;
  if (name == "jpeg") return tether::image_t::JPEG;
  throw std::invalid_argument("unknown image encoding '" + name +
                              "' (expected gray8, png or jpeg)");
}

CameraIntrinsics intrinsicsOf(const tether::image_t& msg) {
  CameraIntrinsics k;
  k.fx = msg.fx;
  k.fy = msg.fy;
  k.cx = msg.cx;
  k.cy = msg.cy;
  return k;
}

}  // namespace tether::common
