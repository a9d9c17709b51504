// The image codec (common/image_codec.h): decodeImage of an image_t whose payload is raw grey,
// PNG or JPEG. Input: byte 0 the encoding code, bytes 1-2 and 3-4 the width and height
// (little-endian), the rest the payload; PNG and JPEG seeds are real files, so the fuzzer works
// on the compressed bytes. Errors: common::ImageCodecError.
#include "common/image_codec.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr size_t kHeader = 5;
  if (size < kHeader) return 0;
  tether::image_t m{};
  m.encoding = static_cast<int8_t>(data[0]);
  m.width = data[1] | (data[2] << 8);
  m.height = data[3] | (data[4] << 8);
  m.data.assign(data + kHeader, data + size);
  m.size = static_cast<int32_t>(m.data.size());
  try {
    const cv::Mat gray = tether::common::decodeImage(m);
    // What decodes must encode again, in every encoding.
    for (int8_t e : {tether::image_t::GRAY8, tether::image_t::PNG, tether::image_t::JPEG})
      tether::common::encodeImage(gray, e, 0);
  } catch (const tether::common::ImageCodecError&) {
  }
  return 0;
}
