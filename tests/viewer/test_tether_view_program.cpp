// The tether-view program over log files (headless PNG frames, video, corrupted logs, channel
// prefix), live over udpm, and over the sample session log when there is one.
#include <signal.h>
#include <spawn.h>
#include <sys/select.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <regex>
#include <thread>

#include "session_log_fixture.h"
#include "sim/world.h"
#include "viewer/draw_style.h"
#include "viewer/frame_outputs.h"
#include "viewer/map_renderer.h"
#include "viewer/viewer.h"

using namespace tether::viewer;
using namespace tether::viewer::testing;
namespace fs = std::filesystem;

namespace {

MapTransform testTransform() {
  return MapTransform::fit(testBounds(), 860, 760 - MapRenderer::kLegendHeight);
}

int countPngs(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

cv::Mat lastPng(const std::string& dir) {
  const int n = countPngs(dir);
  if (n == 0) return {};
  return cv::imread((fs::path(dir) / PngSequence::fileName(n - 1)).string(), cv::IMREAD_COLOR);
}

// The "N bad messages" figure of tether-view's summary line, or -1.
long badMessages(const std::string& output) {
  std::smatch m;
  if (std::regex_search(output, m, std::regex("(\\d+) bad messages"))) return std::stol(m[1]);
  return -1;
}

std::string viewCommand(const std::string& args) {
  return tetherViewPath() + " --headless --bounds " + kTestBoundsArg + " " + args;
}

}  // namespace

TEST_CASE("tether-view renders a logged session headless at the expected pixels",
          "[viewer][program]") {
  const std::string dir = freshTempDir("png");
  const std::string log = dir + "/session.lcmlog";
  writeSessionLog(log);
  std::string out;
  const int rc = runCommand(viewCommand("--log " + log + " --png " + dir + "/frames"), &out);
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(badMessages(out) == 0);
  CHECK(countPngs(dir + "/frames") == expectedFrames(10));
  const cv::Mat last = lastPng(dir + "/frames");
  REQUIRE(!last.empty());
  CHECK(last.size() == cv::Size(1200, 760));
  checkSessionFrame(last, testTransform());
  // The program states the transform it draws with.
  CHECK(out.find("map u = 0.000 + 86.0000 * (x - 0.0000), v = 18.000 + 86.0000 * (8.0000 - y)") !=
        std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("tether-view --record writes a playable video with one frame per period",
          "[viewer][program]") {
  const std::string dir = freshTempDir("video");
  const std::string log = dir + "/session.lcmlog";
  writeSessionLog(log);
  for (int fps : {10, 4}) {
    const std::string video = dir + "/view" + std::to_string(fps) + ".mp4";
    std::string out;
    const int rc = runCommand(
        viewCommand("--log " + log + " --fps " + std::to_string(fps) + " --record " + video), &out);
    INFO(out);
    REQUIRE(rc == 0);
    cv::VideoCapture cap(video);
    REQUIRE(cap.isOpened());
    CHECK(cap.get(cv::CAP_PROP_FRAME_WIDTH) == 1200);
    CHECK(cap.get(cv::CAP_PROP_FRAME_HEIGHT) == 760);
    CHECK(cap.get(cv::CAP_PROP_FPS) == Approx(fps));
    int frames = 0;
    cv::Mat frame, last;
    while (cap.read(frame)) {
      ++frames;
      last = frame.clone();
    }
    CHECK(frames == expectedFrames(fps));
    REQUIRE(!last.empty());
    // Lossy, but the large filled bodies keep their colour.
    const MapTransform t = testTransform();
    CHECK(nearColor(last, t.toPoint(explorerFused(1.0).translation()), style::kExplorer, 0, 45));
    CHECK(nearColor(last, t.toPoint(baseEstimate().translation()), style::kBase, 0, 45));
  }
  fs::remove_all(dir);
}

TEST_CASE("tether-view survives a log with corrupted events and counts them", "[viewer][program]") {
  const std::string dir = freshTempDir("corrupt");
  const std::string bad_log = dir + "/bad.lcmlog", good_log = dir + "/good.lcmlog";
  std::vector<Event> bad;
  std::vector<uint8_t> noise(300);
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<uint8_t>((i * 37 + 11) % 251);
  for (int i = 0; i < 5; ++i) {  // not a tracker_t at all
    bad.push_back(
        {"TRACKER", 1, std::vector<uint8_t>(noise.begin() + i, noise.begin() + 40 + 20 * i)});
  }
  for (int i = 0; i < 3; ++i) {  // a real scan, truncated
    auto scan = encode(makeScan(kT0, 0.0));
    scan.resize(scan.size() / (2 + i));
    bad.push_back({"BASE_LASER", 1, scan});
  }
  for (int i = 0; i < 2; ++i) {  // decodes, but cannot be drawn
    auto pose = makeExplorerPose(kT0, 0.0);
    pose.pose.y = std::nan("");
    bad.push_back({"EXPLORER_POSE", 1, encode(pose)});
  }
  writeLog(bad_log, bad);
  writeSessionLog(good_log);
  // bad events, bytes that are no event at all, the good session, a torn last event.
  std::vector<uint8_t> file = readBytes(bad_log);
  file.insert(file.end(), 64, 0x11);
  const auto good = readBytes(good_log);
  file.insert(file.end(), good.begin(), good.end());
  file.insert(file.end(), good.begin(), good.begin() + 30);
  const std::string log = dir + "/corrupt.lcmlog";
  writeBytes(log, file);

  std::string out;
  const int rc = runCommand(viewCommand("--log " + log + " --png " + dir + "/frames"), &out);
  INFO(out);
  REQUIRE(rc == 0);
  // 5 + 3 + 2 bad events, minus the last of them (LogFile rejects an event followed by junk),
  // plus two damaged stretches (the junk, the torn end) that the reader stepped over.
  CHECK(badMessages(out) == 11);
  CHECK(out.find("damaged log data") != std::string::npos);
  CHECK(countPngs(dir + "/frames") == expectedFrames(10));
  checkSessionFrame(lastPng(dir + "/frames"), testTransform());
  fs::remove_all(dir);
}

TEST_CASE("tether-view --prefix reads one session's channels only", "[viewer][program]") {
  const std::string dir = freshTempDir("prefix");
  auto events = sessionEvents("S1_");
  const std::vector<uint8_t> junk(50, 0x42);
  events.push_back({"TRACKER", 1, junk});  // another session's (or no) traffic: not ours
  const std::string log = dir + "/session.lcmlog";
  writeLog(log, events);
  std::string out;
  const int rc =
      runCommand(viewCommand("--prefix S1_ --log " + log + " --png " + dir + "/frames"), &out);
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(badMessages(out) == 0);
  CHECK(countPngs(dir + "/frames") == expectedFrames(10));
  checkSessionFrame(lastPng(dir + "/frames"), testTransform());
  fs::remove_all(dir);
}

TEST_CASE("tether-view rejects bad command lines with a message", "[viewer][program]") {
  const std::string dir = freshTempDir("cli");
  std::string out;
  CHECK(runCommand(tetherViewPath() + " --headless --bounds 1,2,0,3 --png " + dir + "/x", &out) !=
        0);
  CHECK(out.find("--bounds") != std::string::npos);
  CHECK(runCommand(tetherViewPath() + " --headless --fps 0 --png " + dir + "/x", &out) != 0);
  CHECK(runCommand(tetherViewPath() + " --headless --log /nonexistent.lcmlog --png " + dir + "/x",
                   &out) != 0);
  CHECK(runCommand(tetherViewPath() + " --headless --world no_such_world --png " + dir + "/x",
                   &out) != 0);
  CHECK(out.find("no_such_world") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/x"));  // nothing written on a failed start
  fs::remove_all(dir);
}

TEST_CASE("tether-view follows a live session over udpm and finishes on SIGTERM",
          "[viewer][program][multiprocess]") {
  const std::string dir = freshTempDir("live");
  const std::string url = "udpm://239.255.76.67:17693?ttl=0";
  const std::string frames = dir + "/frames";
  std::vector<std::string> args = {tetherViewPath(), "--headless", "--bounds", kTestBoundsArg,
                                   "--lcm-url",      url,          "--png",    frames};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int out_pipe[2];
  REQUIRE(pipe(out_pipe) == 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  REQUIRE(spawned == 0);
  // Wait until it has subscribed (it says so), at most 20 s.
  std::string said;
  const auto ready_by = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (said.find("listening on") == std::string::npos &&
         std::chrono::steady_clock::now() < ready_by) {
    fd_set fds;
    FD_ZERO(&fds);
    FD_SET(out_pipe[0], &fds);
    timeval tv{0, 100'000};
    if (select(out_pipe[0] + 1, &fds, nullptr, nullptr, &tv) > 0) {
      char buf[256];
      const ssize_t n = read(out_pipe[0], buf, sizeof buf);
      if (n <= 0) break;
      said.append(buf, static_cast<size_t>(n));
    }
  }
  INFO(said);
  if (said.find("listening on") == std::string::npos) {
    kill(pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    close(out_pipe[0]);
    FAIL("tether-view did not start listening");
  }

  lcm::LCM lcm(url);
  REQUIRE(lcm.good());
  for (const auto& e : sessionEvents()) {
    lcm.publish(e.channel, e.data.data(), static_cast<unsigned>(e.data.size()));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(pid, SIGTERM);
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  pid_t done = 0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    close(out_pipe[0]);
    FAIL("tether-view did not stop on SIGTERM");
  }
  char buf[512];
  ssize_t got;
  while ((got = read(out_pipe[0], buf, sizeof buf)) > 0) said.append(buf, static_cast<size_t>(got));
  close(out_pipe[0]);
  INFO(said);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(badMessages(said) == 0);
  const int n = countPngs(frames);
  CHECK(n >= 2);
  CHECK(n <= expectedFrames(10));
  checkSessionFrame(lastPng(frames), testTransform());
  fs::remove_all(dir);
}

TEST_CASE("tether-view renders the sample session logs", "[viewer][program][sample]") {
  // Today's, and one with the float laser scans of before (read as well, none of them bad).
  const std::string log =
      std::string(TETHER_SOURCE_DIR) + "/logs/" +
      GENERATE(as<std::string>{}, "sample_tiny.lcmlog", "sample_tiny_laser_f32.lcmlog");
  INFO(log);
  if (!fs::exists(log)) {
    WARN("SKIPPED: " << log << " is not there yet");
    return;
  }
  // The last fused explorer pose in the log.
  std::optional<tether::pose_estimate_t> last_pose;
  {
    lcm::LogFile in(log, "r");
    REQUIRE(in.good());
    while (const lcm::LogEvent* ev = in.readNextEvent()) {
      if (ev->channel != "EXPLORER_POSE") continue;
      tether::pose_estimate_t m;
      if (m.decode(ev->data, 0, ev->datalen) == ev->datalen) last_pose = m;
    }
  }
  const std::string dir = freshTempDir("sample");
  std::string out;
  const int rc = runCommand(tetherViewPath() + " --headless --world tiny --log " + log + " --png " +
                                dir + "/frames --record " + dir + "/sample.mp4",
                            &out);
  INFO(out);
  REQUIRE(rc == 0);
  CHECK(badMessages(out) == 0);
  CHECK(countPngs(dir + "/frames") >= 2);
  cv::VideoCapture cap(dir + "/sample.mp4");
  CHECK(cap.isOpened());
  if (last_pose) {
    auto world = std::make_shared<const tether::sim::World>(tether::sim::loadWorld("tiny"));
    const MapRenderer map(MapOptions{}, world);
    const cv::Mat last = lastPng(dir + "/frames");
    CHECK(exactColor(last,
                     map.transform().toPoint(Eigen::Vector2d(last_pose->pose.x, last_pose->pose.y)),
                     style::kExplorer));
  }
  fs::remove_all(dir);
}
