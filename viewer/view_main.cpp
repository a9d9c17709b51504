// tether-view: a live top-down view of a session (or of a recorded log), shown in a window
// and/or written as a video and PNG frames. Frames follow message time; the viewer drops
// frames, never messages, and never publishes anything.

#include <sys/select.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>

#include "common/channels.h"
#include "common/lcm_log_reader.h"
#include "common/lcm_node.h"
#include "common/shutdown_signal.h"
#include "sim/world.h"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/visual_fix_t.hpp"
#include "viewer/frame_outputs.h"
#include "viewer/viewer.h"

namespace {

using tether::viewer::Channel;
using tether::viewer::Viewer;

// "x_min,y_min,x_max,y_max" in metres.
tether::viewer::MetricBounds parseBounds(const std::string& text) {
  std::stringstream ss(text);
  double v[4];
  char comma;
  if (!(ss >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3]) || !(v[2] > v[0]) ||
      !(v[3] > v[1])) {
    throw CLI::ValidationError("--bounds",
                               "'" + text + "': expected x_min,y_min,x_max,y_max with max > min");
  }
  tether::viewer::MetricBounds b;
  b.extend({v[0], v[1]});
  b.extend({v[2], v[3]});
  return b;
}

// "WxH" in pixels.
std::pair<int, int> parseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::stringstream ss(text);
  if (!(ss >> w >> x >> h) || x != 'x' || w < 100 || h < 140) {
    throw CLI::ValidationError("--map-size", "'" + text + "': expected WxH, at least 100x140");
  }
  return {w, h};
}

// Waits up to timeout_ms for LCM traffic; true when a message is ready.
bool lcmReady(lcm::LCM& lcm, int timeout_ms) {
  const int fd = lcm.getFileno();
  fd_set fds;
  FD_ZERO(&fds);
  FD_SET(fd, &fds);
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  return select(fd + 1, &fds, nullptr, nullptr, &tv) > 0 && FD_ISSET(fd, &fds);
}

template <typename Msg>
void subscribe(tether::common::LcmNode& node, Viewer& viewer, const char* name, Channel channel) {
  node.subscribe<Msg>(name, [&viewer, channel](const Msg& msg, const std::string&) {
    viewer.onMessage(channel, msg);
  });
}

// Every option of the program, as parsed.
struct Options {
  std::string lcm_url, prefix, log_path, world_name, bounds_text, record, fourcc, png_dir;
  std::string map_size = "860x760";
  double speed = -1.0, fps = 10.0, duration = 0.0;
  bool headless = false, quiet = false;
};

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--lcm-url", o.lcm_url,
                 "LCM URL for live mode (default $LCM_DEFAULT_URL or " +
                     std::string(tether::common::kDefaultLcmUrl) + ")");
  app.add_option("--prefix", o.prefix, "Channel prefix of the session (live and --log)");
  app.add_option("--log", o.log_path, "Read this LCM log file instead of the bus")
      ->check(CLI::ExistingFile);
  app.add_option("--speed", o.speed,
                 "With --log: replay speed in message time (1 = as recorded, 0 = as fast as "
                 "possible). Default 1 with a window, 0 without");
  app.add_option("--world", o.world_name,
                 "World name (sim/worlds/NAME.yaml) or file; without it the "
                 "view is fitted to the plan, poses and laser points");
  app.add_option("--bounds", o.bounds_text, "Fixed view x_min,y_min,x_max,y_max in metres");
  app.add_option("--map-size", o.map_size, "Map canvas WxH in pixels (legend strip included)")
      ->capture_default_str();
  app.add_option("--fps", o.fps, "Frames per second of message time")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--headless", o.headless, "Never open a window (also when $DISPLAY is unset)");
  app.add_option("--record", o.record,
                 "Write a video (.mp4: mp4v, .avi: MJPG); headless without --record or --png "
                 "records tether-view.mp4");
  app.add_option("--fourcc", o.fourcc, "Video codec fourcc instead of the one chosen by extension");
  app.add_option("--png", o.png_dir, "Write every frame as DIR/frame_NNNNNN.png");
  app.add_option("--duration", o.duration,
                 "Stop after this many seconds of message time (0 = until the log ends or Ctrl-C)");
  app.add_flag("--quiet", o.quiet, "Print only errors");
}

// Without a display there is no window: record a video unless PNGs are asked for, and replay
// as fast as possible unless --speed says otherwise.
void settleDefaults(Options& o) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if (!(display && *display) && !(wayland && *wayland)) o.headless = true;
  if (o.headless && o.record.empty() && o.png_dir.empty()) {
    o.record = "tether-view.mp4";
    if (!o.quiet) std::cout << "tether-view: headless, recording " << o.record << "\n";
  }
  if (o.speed < 0.0) o.speed = o.headless ? 0.0 : 1.0;
}

// Where the frames go.
struct Outputs {
  std::unique_ptr<tether::viewer::VideoRecorder> video;
  std::unique_ptr<tether::viewer::PngSequence> pngs;
  std::unique_ptr<tether::viewer::Window> window;
  bool window_closed = false;
};

bool durationReached(Viewer& viewer, int64_t duration_us) {
  const auto& s = viewer.state();
  return duration_us > 0 && s.firstUtime() >= 0 && s.latestUtime() - s.firstUtime() >= duration_us;
}

// Feeds the log's events to the viewer, paced by --speed; returns how many were read.
int64_t replayLog(Viewer& viewer, const Options& o, Outputs& out, int64_t duration_us) {
  int64_t events = 0;
  viewer.facts().source = "log " + std::filesystem::path(o.log_path).filename().string() +
                          (o.speed > 0 ? " x" + std::to_string(o.speed).substr(0, 4) : "");
  tether::common::LcmLogReader log(o.log_path);
  int64_t damaged = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  int64_t msg0 = -1;
  while (const lcm::LogEvent* ev = log.next()) {
    if (log.damagedRegions() > damaged) {
      damaged = log.damagedRegions();
      viewer.state().countBad("LOG", log.lastDamage());
    }
    if (tether::common::shutdownRequested() || out.window_closed ||
        durationReached(viewer, duration_us))
      break;
    ++events;
    if (ev->channel.compare(0, o.prefix.size(), o.prefix) != 0) {
      viewer.state().countIgnored();
      continue;
    }
    viewer.onEncoded(ev->channel.substr(o.prefix.size()), ev->data, ev->datalen);
    if (o.speed > 0.0 && viewer.state().latestUtime() >= 0) {
      if (msg0 < 0) msg0 = viewer.state().latestUtime();
      const auto due =
          wall0 + std::chrono::microseconds(static_cast<int64_t>(
                      static_cast<double>(viewer.state().latestUtime() - msg0) / o.speed));
      while (std::chrono::steady_clock::now() < due && !tether::common::shutdownRequested()) {
        if (out.window && !out.window->poll()) {
          out.window_closed = true;
          break;
        }
        std::this_thread::sleep_until(
            std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(20)));
      }
    }
  }
  if (log.damagedRegions() > damaged) viewer.state().countBad("LOG", log.lastDamage());
  return events;
}

// Listens on the bus until Ctrl-C, the window closes or --duration is reached; returns how
// many messages were handled.
int64_t listenLive(Viewer& viewer, const Options& o, Outputs& out, int64_t duration_us) {
  int64_t events = 0;
  tether::common::LcmNode node(o.lcm_url, o.prefix);
  viewer.facts().source = "live " + node.url() + (o.prefix.empty() ? "" : " prefix " + o.prefix);
  namespace ch = tether::common::channels;
  subscribe<tether::truth_t>(node, viewer, ch::kTruth, Channel::kTruth);
  subscribe<tether::pose_estimate_t>(node, viewer, ch::kExplorerPose, Channel::kExplorerPose);
  subscribe<tether::tracker_t>(node, viewer, ch::kTracker, Channel::kTracker);
  subscribe<tether::laser_scan_t>(node, viewer, ch::kBaseLaser, Channel::kBaseLaser);
  subscribe<tether::plan_t>(node, viewer, ch::kPlan, Channel::kPlan);
  subscribe<tether::occupancy_grid_t>(node, viewer, ch::kFloorMap, Channel::kFloorMap);
  subscribe<tether::capture_t>(node, viewer, ch::kCapture, Channel::kCapture);
  subscribe<tether::status_t>(node, viewer, ch::kStatus, Channel::kStatus);
  subscribe<tether::image_t>(node, viewer, ch::kExplorerCamera, Channel::kExplorerCamera);
  subscribe<tether::image_t>(node, viewer, ch::kBaseCamera, Channel::kBaseCamera);
  subscribe<tether::visual_fix_t>(node, viewer, ch::kVisualFix, Channel::kVisualFix);
  // Frames that come due while messages keep arriving are drawn once the socket is empty,
  // so a slow frame never makes the viewer's receive buffer overflow for long.
  viewer.setDeferred(true);
  if (!o.quiet) {
    std::printf("tether-view: listening on %s\n", node.url().c_str());
    std::fflush(stdout);
  }
  while (!tether::common::shutdownRequested() && !out.window_closed &&
         !durationReached(viewer, duration_us)) {
    if (lcmReady(node.lcm(), 50)) {
      if (node.lcm().handle() < 0) throw std::runtime_error("LCM error on " + node.url());
      ++events;
      while (lcmReady(node.lcm(), 0) && events % 10000 != 0) {
        if (node.lcm().handle() < 0) throw std::runtime_error("LCM error on " + node.url());
        ++events;
      }
    }
    viewer.state().setExternalBad(node.badMessageCount(), node.lastError());
    viewer.flush();
    if (out.window && !out.window->poll()) out.window_closed = true;
  }
  viewer.state().setExternalBad(node.badMessageCount(), node.lastError());
  return events;
}

void printMapTransform(Viewer& viewer) {
  const auto& t = viewer.map().transform();
  if (viewer.map().hasTransform()) {
    std::printf("tether-view: map u = %.3f + %.4f * (x - %.4f), v = %.3f + %.4f * (%.4f - y)\n",
                t.offsetU(), t.scale(), t.xMin(), t.offsetV(), t.scale(), t.yMax());
  } else {
    std::printf("tether-view: map fitted to the session (no --world or --bounds)\n");
  }
}

void printSummary(Viewer& viewer, const Options& o, const Outputs& out, int64_t events) {
  std::printf(
      "tether-view: %lld events, %lld frames (%lld skipped, %lld dropped), %lld bad "
      "messages, %.2f s of message time%s%s\n",
      static_cast<long long>(events), static_cast<long long>(viewer.facts().frames_rendered),
      static_cast<long long>(viewer.facts().frames_skipped),
      static_cast<long long>(viewer.facts().frames_dropped),
      static_cast<long long>(viewer.state().badCount()), viewer.state().sessionSeconds(),
      out.video ? (", video " + o.record).c_str() : "",
      out.pngs ? (", PNGs in " + o.png_dir).c_str() : "");
  if (viewer.state().badCount() > 0) {
    std::printf("tether-view: last bad message: %s\n", viewer.state().lastError().c_str());
  }
}

// Throws CLI::Error for a bad --map-size or --bounds, std::exception for everything else.
void run(const Options& o) {
  tether::viewer::ViewerOptions options;
  options.fps = o.fps;
  std::tie(options.map.width, options.map.height) = parseSize(o.map_size);
  if (!o.bounds_text.empty()) options.map.bounds = parseBounds(o.bounds_text);
  std::shared_ptr<const tether::sim::World> world;
  if (!o.world_name.empty()) {
    world = std::make_shared<const tether::sim::World>(tether::sim::loadWorld(o.world_name));
  }

  Outputs out;
  if (!o.record.empty())
    out.video = std::make_unique<tether::viewer::VideoRecorder>(o.record, o.fps, o.fourcc);
  if (!o.png_dir.empty()) out.pngs = std::make_unique<tether::viewer::PngSequence>(o.png_dir);
  if (!o.headless) out.window = std::make_unique<tether::viewer::Window>("tether-view");

  Viewer viewer(options, world, [&out](const cv::Mat& frame, int64_t, int64_t) {
    if (out.video) out.video->write(frame);
    if (out.pngs) out.pngs->write(frame);
    if (out.window && !out.window->show(frame)) out.window_closed = true;
  });
  if (!o.quiet) printMapTransform(viewer);
  tether::common::installShutdownHandlers();
  const int64_t duration_us = static_cast<int64_t>(o.duration * 1e6);
  const int64_t events = o.log_path.empty() ? listenLive(viewer, o, out, duration_us)
                                            : replayLog(viewer, o, out, duration_us);
  viewer.finish();
  if (out.video) out.video->close();
  if (!o.quiet) printSummary(viewer, o, out, events);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-view: top-down view of a tether session (walls, plan, laser scan, tracker ray, "
      "robots with 2-sigma covariance ellipses, odometry and true tracks, captures), the latest "
      "camera images and a status panel. Live from the bus, or from a log file with --log. "
      "Frames follow message time (--fps); it drops frames, never messages."};
  Options o;
  addOptions(app, o);
  CLI11_PARSE(app, argc, argv);
  settleDefaults(o);
  try {
    run(o);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tether-view: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
