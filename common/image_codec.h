#pragma once
// Conversion between cv::Mat (8-bit grey) and tether::image_t (raw GRAY8, PNG or JPEG).

#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/camera_intrinsics.h"
#include "tether/image_t.hpp"

namespace tether::common {

class ImageCodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Encodes an 8-bit single-channel image. JPEG quality 0..100.
tether::image_t encodeImage(const cv::Mat& gray, int8_t encoding, int64_t utime,
                            const CameraIntrinsics& k = {}, double pan = 0.0,
                            int64_t request_id = -1, int jpeg_quality = 92);

// A JPEG message from bytes a camera compressed itself (not compressed again). Throws
// ImageCodecError when the bytes are not a JPEG file.
tether::image_t jpegImageMessage(const std::vector<uint8_t>& jpeg, int width, int height,
                                 int64_t utime, const CameraIntrinsics& k = {}, double pan = 0.0,
                                 int64_t request_id = -1);

// The pinhole intrinsics a message carries (all 0 when the driver gives none).
CameraIntrinsics intrinsicsOf(const tether::image_t& msg);

// The largest image decodeImage accepts (8192 x 4096): far above any camera tether drives, and
// a bound on what one forged message can make a process allocate.
constexpr int64_t kMaxImagePixels = int64_t{1} << 25;

// Decodes to an 8-bit single-channel image. Throws ImageCodecError when the payload is
// truncated, not of the stated encoding, of another size than width x height (checked on its
// header, before anything is decoded) or larger than kMaxImagePixels.
cv::Mat decodeImage(const tether::image_t& msg);

const char* encodingName(int8_t encoding);
// "gray8", "png" or "jpeg" to the code; throws std::invalid_argument naming the text.
int8_t encodingFromName(const std::string& name);

}  // namespace tether::common
