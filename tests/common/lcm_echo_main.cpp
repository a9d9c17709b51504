// Test helper: answers every odometry_t on PING with the same message on PONG, until SIGTERM.
#include "common/lcm_node.h"
#include "common/shutdown_signal.h"
#include "tether/odometry_t.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  tether::common::installShutdownHandlers();
  tether::common::LcmNode node(argv[1], "");
  node.subscribe<tether::odometry_t>(
      "PING", [&](const tether::odometry_t& m, const std::string&) { node.publish("PONG", m); });
  while (!tether::common::shutdownRequested()) node.handle(100);
  return 0;
}
