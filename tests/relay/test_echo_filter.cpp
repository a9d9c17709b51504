#include <catch2/catch.hpp>

#include "relay/echo_filter.h"

TEST_CASE("the echo filter recognises each publication once and forgets old ones", "[relay]") {
  tether::relay::EchoFilter f(1.0);
  const uint8_t a[] = {1, 2, 3}, b[] = {1, 2, 4};
  f.remember("X", a, 3, 0.0);
  f.remember("X", a, 3, 0.0);  // a duplicate published twice comes back twice
  CHECK_FALSE(f.isEcho("X", b, 3, 0.1));
  CHECK_FALSE(f.isEcho("Y", a, 3, 0.1));
  CHECK(f.isEcho("X", a, 3, 0.1));
  CHECK(f.isEcho("X", a, 3, 0.2));
  CHECK_FALSE(f.isEcho("X", a, 3, 0.3));  // a third copy is someone else's
  f.remember("X", b, 3, 1.0);
  CHECK(f.waiting() == 1);
  CHECK_FALSE(f.isEcho("X", b, 3, 2.5));  // too late: forgotten
  CHECK(f.waiting() == 0);
}
