// Authentication of the command channels (common/message_auth.h, LcmNode::authenticate): a
// tagged message is delivered, an untagged or altered one is dropped and counted, and bad key
// files are refused by name.
#include <lcm/lcm_coretypes.h>
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/lcm_log_reader.h"
#include "common/lcm_node.h"
#include "common/message_auth.h"
#include "tether/odometry_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace fs = std::filesystem;
using tether::common::AuthKeyError;
using tether::common::LcmNode;
using tether::common::MessageAuthenticator;

namespace {

std::vector<uint8_t> key(uint8_t first) {
  std::vector<uint8_t> k(32);
  for (size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(first + 7 * i);
  return k;
}

std::string keyFile(const std::string& name, const std::string& text, mode_t mode = 0600) {
  const fs::path dir = fs::temp_directory_path() / "tether_message_auth";
  fs::create_directories(dir);
  const std::string file = (dir / name).string();
  std::ofstream(file) << text;
  ::chmod(file.c_str(), mode);
  return file;
}

std::string errorOf(const std::string& file) {
  try {
    MessageAuthenticator::fromKeyFile(file);
  } catch (const AuthKeyError& e) {
    return e.what();
  }
  return "";
}

std::vector<uint8_t> encoded(const tether::velocity_cmd_t& m) {
  std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

}  // namespace

TEST_CASE("a tag verifies only with its key, channel and bytes", "[auth]") {
  const MessageAuthenticator a(key(1)), other(key(2));
  const std::vector<uint8_t> msg{1, 2, 3, 4, 5, 6, 7, 8};
  const auto t = a.tagged("EXPLORER_CMD", msg.data(), msg.size());
  REQUIRE(t.size() == msg.size() + MessageAuthenticator::kTagBytes);
  CHECK(a.verify("EXPLORER_CMD", t.data(), t.size()) == msg.size());
  CHECK_FALSE(other.verify("EXPLORER_CMD", t.data(), t.size()));
  CHECK_FALSE(a.verify("BASE_CMD", t.data(), t.size()));  // moved to another channel
  for (size_t i = 0; i < t.size(); ++i) {                 // any byte altered
    std::vector<uint8_t> bad = t;
    bad[i] ^= 0x01;
    CHECK_FALSE(a.verify("EXPLORER_CMD", bad.data(), bad.size()));
  }
  CHECK_FALSE(a.verify("EXPLORER_CMD", msg.data(), msg.size()));  // untagged, shorter than a tag
  CHECK_THROWS_AS(MessageAuthenticator(std::vector<uint8_t>(15, 1)), AuthKeyError);
}

TEST_CASE("the command channels are the covered ones, with or without a prefix", "[auth]") {
  for (const char* ch : {"EXPLORER_CMD", "BASE_CMD", "CAMERA_REQUEST", "RELOCATION",
                         "R2_EXPLORER_CMD", "R2_CAMERA_REQUEST"})
    CHECK(MessageAuthenticator::covers(ch));
  for (const char* ch : {"EXPLORER_ODOM", "TRACKER", "CAPTURE", "STATUS", "CMD_LOG"})
    CHECK_FALSE(MessageAuthenticator::covers(ch));
}

TEST_CASE("key files: hexadecimal, long enough, private", "[auth]") {
  const std::string hex = "00112233445566778899aabbccddeeff0123456789ABCDEF";
  CHECK_NOTHROW(MessageAuthenticator::fromKeyFile(keyFile("good.key", hex + "\n")));
  const std::string absent = (fs::temp_directory_path() / "tether_message_auth/none.key").string();
  CHECK(errorOf(absent).find("does not exist") != std::string::npos);
  const std::string open_key = keyFile("open.key", hex, 0644);
  CHECK(errorOf(open_key).find(open_key) != std::string::npos);
  CHECK(errorOf(open_key).find("chmod 600") != std::string::npos);
  CHECK(errorOf(keyFile("short.key", "00112233")).find("8 hexadecimal digits") !=
        std::string::npos);
  CHECK(errorOf(keyFile("text.key", hex + "xyz")).find("'x'") != std::string::npos);
  CHECK(errorOf(keyFile("odd.key", hex + "a")).find("odd") != std::string::npos);
}

TEST_CASE("an authenticated node delivers tagged commands and drops the rest, counted",
          "[auth][lcm]") {
  LcmNode node("memq://", "R_");
  node.authenticate(std::make_shared<const MessageAuthenticator>(key(1)));
  std::vector<double> got;
  int odometry = 0;
  node.subscribe<tether::velocity_cmd_t>(
      "EXPLORER_CMD",
      [&](const tether::velocity_cmd_t& m, const std::string&) { got.push_back(m.v); });
  node.subscribe<tether::odometry_t>(
      "EXPLORER_ODOM", [&](const tether::odometry_t&, const std::string&) { ++odometry; });
  tether::velocity_cmd_t cmd{};
  cmd.utime = 10;
  cmd.v = 0.25;
  node.publish("EXPLORER_CMD", cmd);  // tagged by the node
  // A forger on the bus without the key: the plain message, and one with another key's tag.
  cmd.v = 9.0;
  const auto plain = encoded(cmd);
  node.lcm().publish("R_EXPLORER_CMD", plain.data(), static_cast<unsigned>(plain.size()));
  const auto forged =
      MessageAuthenticator(key(2)).tagged("R_EXPLORER_CMD", plain.data(), plain.size());
  node.lcm().publish("R_EXPLORER_CMD", forged.data(), static_cast<unsigned>(forged.size()));
  node.publish("EXPLORER_ODOM", tether::odometry_t{});  // not a command channel: untagged
  for (int i = 0; i < 10; ++i) node.handle(20);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == 0.25);
  CHECK(odometry == 1);
  CHECK(node.unauthenticated().at("R_EXPLORER_CMD") == 2);
  CHECK(node.badMessageCount() == 2);
}

TEST_CASE("a logged tagged command reads back from the log without its tag", "[auth][log]") {
  const MessageAuthenticator a(key(3));
  tether::velocity_cmd_t cmd{};
  cmd.utime = 42;
  cmd.omega = -0.5;
  const auto bytes = encoded(cmd);
  auto tagged = a.tagged("EXPLORER_CMD", bytes.data(), bytes.size());
  lcm::LogEvent ev{};
  ev.channel = "EXPLORER_CMD";
  ev.datalen = static_cast<int32_t>(tagged.size());
  ev.data = tagged.data();
  tether::velocity_cmd_t back{};
  REQUIRE(tether::common::decodeEvent(ev, back));
  CHECK(back.utime == 42);
  CHECK(back.omega == -0.5);
  // On a channel that is not a command's, trailing bytes are damage, not a tag.
  ev.channel = "EXPLORER_ODOM";
  CHECK_FALSE(tether::common::decodeEvent(ev, back));
}
