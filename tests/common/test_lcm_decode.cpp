#include <catch2/catch.hpp>
#include <cstring>
#include <string>
#include <vector>

#include "common/lcm_decode.h"
#include "common/message_validation.h"
#include "common/status_message.h"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/status_t.hpp"
#include "tether/truth_t.hpp"

using tether::common::decodeMessage;

namespace {
template <typename Msg>
std::vector<uint8_t> encoded(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}
void putBigEndian32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(v >> (24 - 8 * k));
}
}  // namespace

TEST_CASE("a decoder refuses a count above the bytes that follow before allocating", "[lcm]") {
  tether::laser_scan_t scan{};
  scan.ranges_mm = {1000, 2000};
  scan.num_ranges = 2;
  std::vector<uint8_t> b = encoded(scan);
  REQUIRE(b.size() == 8 + 8 + 4 * 4 + 4 + 2 * 2);
  putBigEndian32(b, b.size() - 8, 1000000);  // num_ranges; 4 bytes follow, not 2 MB
  tether::laser_scan_t out;
  CHECK(out.decode(b.data(), 0, static_cast<int>(b.size())) < 0);
  CHECK(out.ranges_mm.capacity() == 0);
  CHECK_FALSE(decodeMessage(b.data(), b.size(), out));

  putBigEndian32(b, b.size() - 8, 2);
  REQUIRE(decodeMessage(b.data(), b.size(), out));
  CHECK(out.ranges_mm == scan.ranges_mm);
}

TEST_CASE("a string of length 0 on the wire is undecodable, not an exception", "[lcm]") {
  const tether::status_t s =
      tether::common::makeStatus(5, "sim", "running", "", 1, 2, {{"steps", 3}});
  std::vector<uint8_t> b = encoded(s);
  // Fingerprint (8), utime (8), then the length of `process` ("sim" and its NUL: 4).
  REQUIRE(b[16 + 3] == 4);
  putBigEndian32(b, 16, 0);
  tether::status_t out;
  int n = 0;
  CHECK_NOTHROW(n = out.decode(b.data(), 0, static_cast<int>(b.size())));
  CHECK(n < 0);
  CHECK_FALSE(decodeMessage(b.data(), b.size(), out));

  // The same for an element of a string array, with the length -2^31 (length - 1 overflowed).
  tether::truth_t t{};
  t.num_robots = 1;
  t.names = {"base"};
  t.poses.resize(1);
  std::vector<uint8_t> tb = encoded(t);
  REQUIRE(tb[8 + 8 + 4 + 3] == 5);  // fingerprint, utime, num_robots, then the length of "base"
  putBigEndian32(tb, 8 + 8 + 4, 0x80000000u);
  tether::truth_t tout;
  CHECK_NOTHROW(n = tout.decode(tb.data(), 0, static_cast<int>(tb.size())));
  CHECK(n < 0);
}

TEST_CASE("decodeMessage takes only one whole message of its own type", "[lcm]") {
  tether::odometry_t o{};
  o.utime = 7;
  std::vector<uint8_t> b = encoded(o);
  tether::odometry_t out;
  CHECK(decodeMessage(b.data(), b.size(), out));
  CHECK(out.utime == 7);
  tether::laser_scan_t other;
  CHECK_FALSE(decodeMessage(b.data(), b.size(), other));  // another type's fingerprint
  b.push_back(0);
  CHECK_FALSE(decodeMessage(b.data(), b.size(), out));      // a trailing byte
  CHECK_FALSE(decodeMessage(b.data(), b.size() - 2, out));  // cut off
}

TEST_CASE("a forged STATUS with a huge name or negative progress is invalid", "[lcm]") {
  using tether::common::validate;
  tether::status_t s =
      tether::common::makeStatus(5, "explorer", "mapping", "leg 1", 3, 19, {{"captures", 3}});
  CHECK_FALSE(validate(s));
  tether::status_t big = s;
  big.process = std::string(15000, 'x');
  REQUIRE(validate(big));
  CHECK_THAT(*validate(big), Catch::Contains("15000"));
  tether::status_t none = s;
  none.process.clear();
  CHECK(validate(none));
  tether::status_t negative = s;
  negative.done = -1;
  CHECK(validate(negative));
  tether::status_t detail = s;
  detail.detail = std::string(5000, 'd');
  CHECK(validate(detail));
}
