// tether-sim: stands in for the hardware drivers (laser, cameras, wheel bases) of the base and
// the explorer. Publishes TRUTH, BASE_ODOM, EXPLORER_ODOM, BASE_LASER, camera images on
// request, STATUS; obeys BASE_CMD, EXPLORER_CMD and CAMERA_REQUEST. Time is simulation time
// starting at a fixed epoch; --speed scales it against the wall clock (only for pacing).
// --profile realistic (the default) turns on the sensors' error sources and the drivers'
// timing: sensor messages are published late and stamped with their robot's clock
// (sim/sensor_timing.h); TRUTH and STATUS always carry simulation time.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <thread>

#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/param_reader.h"
#include "common/shutdown_signal.h"
#include "occupancy/map_server_file.h"
#include "sim/floor_plan_export.h"
#include "sim/sensor_profile.h"
#include "sim/chessboard_views.h"
#include "sim/scene_variants.h"
#include "sim/simulation.h"
#include "sim/top_down_map.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/status_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace ch = tether::common::channels;
using tether::common::Pose2;
using tether::sim::RobotId;
using tether::sim::Simulation;

namespace {

int writeSnapshot(Simulation& sim, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const auto& w = sim.world();
  const auto t =
      tether::sim::mapTransformFor(w, w.bounds().second.x() - w.bounds().first.x() > 10 ? 40 : 80);
  cv::Mat map = tether::sim::drawTopDownMap(w, t);
  const std::string map_file = (fs::path(dir) / "map.png").string();
  const std::string exp_file = (fs::path(dir) / "explorer_camera.png").string();
  const std::string base_file = (fs::path(dir) / "base_camera.png").string();
  // Point the base camera at the explorer, so that the helix target is in view.
  const Pose2 b = sim.truePose(RobotId::kBase), e = sim.truePose(RobotId::kExplorer);
  sim.setPan(std::atan2(e.y - b.y, e.x - b.x) - b.theta);
  if (!cv::imwrite(map_file, map) || !cv::imwrite(exp_file, sim.renderExplorerCamera()) ||
      !cv::imwrite(base_file, sim.renderBaseCamera())) {
    std::cerr << "tether-sim: cannot write snapshot images into '" << dir << "'\n";
    return 1;
  }
  std::cout << "tether-sim: wrote " << map_file << ", " << exp_file << ", " << base_file << "\n";
  return 0;
}

// Chessboard images for tether-calibrate-camera: the board held in front of one camera at its
// robot's start, written as the camera delivers them, with the simulator's truth beside them.
int writeChessboardImages(const Simulation& sim, const std::string& dir, const std::string& which,
                          int views, uint64_t seed) {
  namespace fs = std::filesystem;
  const auto& w = sim.world();
  const bool base = which == "base";
  const tether::sim::CameraModel& model = base ? w.base_camera : w.explorer_camera;
  const Pose2 at = base ? w.base_start : w.explorer_start;
  const tether::sim::Chessboard board;
  const auto placements = tether::sim::chessboardPlacements(at, model, board, views, seed);
  tether::sim::RenderEffects fx;
  fx.noise_sigma = sim.options().image_noise;
  std::mt19937_64 rng(seed + 1);
  fs::create_directories(dir);
  const auto images = tether::sim::renderChessboardViews(w, at, model, board, placements, fx, &rng);
  for (size_t i = 0; i < images.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "board_%03zu.png", i);
    if (!cv::imwrite((fs::path(dir) / name).string(), images[i])) {
      std::cerr << "tether-sim: cannot write chessboard images into '" << dir << "'\n";
      return 1;
    }
  }
  tether::common::CameraCalibration truth = tether::sim::trueCalibration(model);
  truth.source = "tether-sim truth: world " + w.name + ", " + which + " camera (not an estimate)";
  tether::common::saveCalibration(truth, (fs::path(dir) / "simulated_truth.yaml").string());
  std::cout << "tether-sim: wrote " << images.size() << " chessboard images (" << board.inner_cols
            << "x" << board.inner_rows << " inner corners, " << board.square_m
            << " m squares) of the " << which << " camera and simulated_truth.yaml into " << dir
            << " (seed " << seed << ")\n";
  return 0;
}

struct CameraJob {
  RobotId camera;
  int64_t request_id;
};

// Messages waiting for their publication time, in that order (then in the order queued).
class Outbox {
 public:
  void add(int64_t publish_utime, std::function<void()> send) {
    queue_.emplace(std::make_pair(publish_utime, seq_++), std::move(send));
  }
  // Sends everything due by `utime`; returns how many.
  int64_t sendDue(int64_t utime) {
    int64_t n = 0;
    while (!queue_.empty() && queue_.begin()->first.first <= utime) {
      queue_.begin()->second();
      queue_.erase(queue_.begin());
      ++n;
    }
    return n;
  }

 private:
  std::map<std::pair<int64_t, int64_t>, std::function<void()>> queue_;
  int64_t seq_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-sim: simulated laser, cameras and wheel bases of the base and explorer robots"};
  std::string world_name = "two_rooms", lcm_url, prefix, snapshot, encoding_name = "png";
  std::string profile_name = "realistic";
  bool free_clocks = false;
  std::string scene = "mapped", chessboard_dir, chessboard_camera = "explorer";
  int chessboard_views = 20;
  double speed = 1.0, camera_rate = 0.0, duration = 0.0;
  uint64_t seed = 1;
  tether::sim::SimulationOptions opt;
  app.add_option("--world", world_name, "world name (sim/worlds/NAME.yaml) or path to a world file")
      ->capture_default_str();
  app.add_option("--speed", speed, "simulation seconds per wall second; 0: as fast as possible")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of every random stream (reported in STATUS)")
      ->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or udpm default)");
  app.add_option("--prefix", prefix, "prefix of every channel name");
  app.add_option("--snapshot", snapshot,
                 "write DIR/map.png, DIR/explorer_camera.png, DIR/base_camera.png and exit");
  std::string floor_plan_dir;
  double floor_plan_resolution = 0.05;
  app.add_option("--export-floor-plan", floor_plan_dir,
                 "write the world's free space as a map-server floor plan (DIR/WORLD.yaml and "
                 "DIR/WORLD.pgm: walls and boxes occupied, the reachable floor free) and exit");
  app.add_option("--floor-plan-resolution", floor_plan_resolution,
                 "m per cell of --export-floor-plan")
      ->check(CLI::Range(0.005, 1.0))
      ->capture_default_str();
  app.add_option("--scene", scene,
                 "scene of the world: mapped (as its file describes it), changed or another "
                 "variant the world declares (sim/worlds/README.md)")
      ->capture_default_str();
  app.add_option("--chessboard-images", chessboard_dir,
                 "write images of a calibration chessboard held in front of a camera into DIR "
                 "(for tether-calibrate-camera) and exit");
  app.add_option("--chessboard-camera", chessboard_camera, "camera of --chessboard-images")
      ->check(CLI::IsMember({"explorer", "base"}))
      ->capture_default_str();
  app.add_option("--chessboard-views", chessboard_views, "images of --chessboard-images")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--camera-rate", camera_rate,
                 "also stream EXPLORER_CAMERA at this rate (Hz of sim time; 0: only on request)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--duration", duration,
                 "end after this many simulation seconds (0: run until signalled)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_option("--image-encoding", encoding_name,
                 "gray8, png or jpeg (a camera that compresses itself always sends its JPEG)")
      ->capture_default_str();
  app.add_option("--physics-rate", opt.physics_rate_hz, "physics steps per simulation second")
      ->check(CLI::Range(10.0, 10000.0))
      ->capture_default_str();
  app.add_option("--odom-rate", opt.odom_rate_hz,
                 "odometry and truth messages per simulation second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--profile", profile_name,
                 "sensor profile: realistic (error sources of real devices, drivers' latency, "
                 "robot clocks) or ideal (exact geometry, for tests)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_flag("--free-clocks", free_clocks,
               "realistic: the robots' clocks are not synchronised (offset and drift of the "
               "world's timing.free_*)");
  std::vector<std::string> sensors_off;
  app.add_option("--sensor-off", sensors_off,
                 "switch these error sources off on top of the profile (comma separated: laser, "
                 "timing or a camera source, e.g. rocking; see tether-bench error_sources)")
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  opt.seed = seed;
  opt.truth_rate_hz = opt.odom_rate_hz;

  int8_t encoding = 0;
  std::unique_ptr<Simulation> sim;
  try {
    encoding = tether::common::encodingFromName(encoding_name);
    tether::sim::World world = tether::sim::loadWorld(world_name);
    tether::sim::applySensorProfile(world, tether::sim::sensorProfileFromName(profile_name));
    tether::sim::switchOffErrorSources(world, sensors_off);
    if (free_clocks) world.timing.synchronised = false;
    tether::sim::applyScene(world, scene);
    sim = std::make_unique<Simulation>(std::move(world), opt);
  } catch (const std::exception& e) {
    std::cerr << "tether-sim: " << e.what() << "\n";
    return 2;
  }
  if (!snapshot.empty()) return writeSnapshot(*sim, snapshot);
  if (!floor_plan_dir.empty()) {
    try {
      const auto& w = sim->world();
      std::cout << "tether-sim: wrote "
                << tether::occupancy::saveMapServerFile(
                       tether::sim::worldFloorPlan(w, floor_plan_resolution), floor_plan_dir,
                       w.name)
                << "\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "tether-sim: " << e.what() << "\n";
      return 1;
    }
  }
  if (!chessboard_dir.empty()) {
    try {
      return writeChessboardImages(*sim, chessboard_dir, chessboard_camera, chessboard_views, seed);
    } catch (const std::exception& e) {
      std::cerr << "tether-sim: " << e.what() << "\n";
      return 2;
    }
  }

  tether::common::installShutdownHandlers();
  std::unique_ptr<tether::common::LcmNode> node;
  try {
    node = std::make_unique<tether::common::LcmNode>(lcm_url, prefix);
  } catch (const std::exception& e) {
    std::cerr << "tether-sim: " << e.what() << "\n";
    return 2;
  }
  using tether::sim::Stream;
  tether::sim::DriverTiming timing(sim->world().timing, seed * 7919 + 5, sim->utime());
  std::cerr << "tether-sim: world '" << sim->world().name << "' (" << sim->world().source
            << "), scene " << sim->world().scene << ", seed " << seed << ", profile " << profile_name << ", speed " << speed << ", LCM "
            << node->url() << ", prefix '" << prefix << "'\n";
  if (sim->world().timing.enabled) {
    std::cerr << "tether-sim: explorer clock " << 1e3 * timing.explorerClockOffset(sim->utime())
              << " ms off the base's" << (sim->world().timing.synchronised ? " (synchronised)" : "")
              << "\n";
  }

  int64_t camera_rejected = 0;
  std::deque<CameraJob> jobs;
  auto on_cmd = [&](RobotId id) {
    return [&sim, id](const tether::velocity_cmd_t& m, const std::string&) {
      if (m.stop) {
        sim->stop(id);
        return;
      }
      sim->command(id, {m.v, m.omega});  // rejects and counts NaN and absurd speeds
    };
  };
  node->subscribe<tether::velocity_cmd_t>(ch::kBaseCmd, on_cmd(RobotId::kBase),
                                          tether::common::validateMessage<tether::velocity_cmd_t>);
  node->subscribe<tether::velocity_cmd_t>(ch::kExplorerCmd, on_cmd(RobotId::kExplorer),
                                          tether::common::validateMessage<tether::velocity_cmd_t>);
  node->subscribe<tether::camera_request_t>(
      ch::kCameraRequest,
      [&](const tether::camera_request_t& m, const std::string&) {
        RobotId cam;
        if (m.camera == "base") {
          cam = RobotId::kBase;
        } else if (m.camera == "explorer") {
          cam = RobotId::kExplorer;
        } else {
          ++camera_rejected;
          return;
        }
        if (m.action != tether::camera_request_t::CAPTURE) {
          if (cam != RobotId::kBase) {  // the explorer camera has no pan head
            ++camera_rejected;
            return;
          }
          sim->setPan(m.pan);
        }
        if (m.action != tether::camera_request_t::SET_PAN) jobs.push_back({cam, m.request_id});
      },
      tether::common::validateMessage<tether::camera_request_t>);

  Outbox outbox;
  int64_t published = 0;
  auto publish_image = [&](RobotId cam, int64_t request_id) {
    const bool base = cam == RobotId::kBase;
    std::vector<uint8_t> jpeg;
    const cv::Mat img = base ? sim->renderBaseCamera(&jpeg) : sim->renderExplorerCamera(&jpeg);
    // A camera driver reports the nominal intrinsics; calibrations come from files.
    const auto k = (base ? sim->world().base_camera : sim->world().explorer_camera).intrinsics();
    const double pan = base ? sim->pan() : 0.0;
    const auto d =
        timing.deliver(base ? Stream::kBaseCamera : Stream::kExplorerCamera, sim->utime());
    auto m = std::make_shared<tether::image_t>(
        jpeg.empty()
            ? tether::common::encodeImage(img, encoding, d.stamp, k, pan, request_id)
            : tether::common::jpegImageMessage(jpeg, img.cols, img.rows, d.stamp, k, pan,
                                               request_id));
    outbox.add(d.publish_utime, [&node, m, base] {
      node->publish(base ? ch::kBaseCamera : ch::kExplorerCamera, *m);
    });
  };

  const auto wall0 = std::chrono::steady_clock::now();
  const int64_t sim0 = sim->utime();
  const int64_t camera_period =
      camera_rate > 0 ? static_cast<int64_t>(std::llround(1e6 / camera_rate)) : 0;
  int64_t next_camera = sim0 + camera_period;
  int64_t next_status = sim0;
  while (!tether::common::shutdownRequested()) {
    if (duration > 0 && sim->time() >= duration) break;
    const tether::sim::StepEvents ev = sim->step();
    const int64_t now = sim->utime();
    if (ev.truth_due) {
      tether::truth_t t;
      t.utime = now;
      t.num_robots = 2;
      t.names = {"base", "explorer"};
      t.poses = {tether::common::toLcm(sim->truePose(RobotId::kBase)),
                 tether::common::toLcm(sim->truePose(RobotId::kExplorer))};
      node->publish(ch::kTruth, t);
      ++published;
    }
    if (ev.odom_due) {
      for (RobotId id : {RobotId::kBase, RobotId::kExplorer}) {
        const auto s = sim->takeOdometry(id);
        const bool base = id == RobotId::kBase;
        const auto d =
            timing.deliver(base ? Stream::kBaseOdometry : Stream::kExplorerOdometry, s.utime);
        tether::odometry_t m;
        m.utime = d.stamp;
        m.pose = tether::common::toLcm(s.pose);
        m.d_left = s.d_left;
        m.d_right = s.d_right;
        m.v = s.v;
        m.omega = s.omega;
        m.distance = s.distance;
        outbox.add(d.publish_utime, [&node, m, base] {
          node->publish(base ? ch::kBaseOdom : ch::kExplorerOdom, m);
        });
      }
    }
    if (ev.laser_due) {
      // Stamped with beam 0's time; published once the last beam is in.
      const auto d = timing.deliver(Stream::kBaseLaser, sim->laserScanStartUtime(), now);
      auto m = std::make_shared<tether::laser_scan_t>();
      m->utime = d.stamp;
      m->angle_min = static_cast<float>(tether::sim::laserAngleMin(sim->world().laser));
      m->angle_increment = static_cast<float>(tether::sim::laserIncrement(sim->world().laser));
      m->range_min = static_cast<float>(sim->world().laser.range_min);
      m->range_max = static_cast<float>(sim->world().laser.range_max);
      m->ranges = sim->laserScan();
      m->num_ranges = static_cast<int32_t>(m->ranges.size());
      outbox.add(d.publish_utime, [&node, m] { node->publish(ch::kBaseLaser, *m); });
    }
    if (camera_period > 0 && now >= next_camera) {
      publish_image(RobotId::kExplorer, -1);
      next_camera += camera_period;
    }
    while (!jobs.empty()) {
      publish_image(jobs.front().camera, jobs.front().request_id);
      jobs.pop_front();
    }
    published += outbox.sendDue(now);
    const double wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (now >= next_status) {
      const auto& c = sim->counters();
      tether::status_t st;
      st.utime = now;
      st.process = "sim";
      st.state = "running";
      std::ostringstream detail;
      detail << "world " << sim->world().name << " scene " << sim->world().scene << " seed " << seed << " speed " << speed
             << " achieved " << (wall_s > 0 ? sim->time() / wall_s : 0.0) << " profile "
             << profile_name;
      st.detail = detail.str();
      st.done = static_cast<int32_t>(sim->time());
      st.total = static_cast<int32_t>(duration);
      st.counter_names = {"commands_accepted",
                          "commands_rejected",
                          "bad_messages",
                          "camera_requests_rejected",
                          "command_timeouts",
                          "collisions_base",
                          "collisions_explorer",
                          "hazard_crossings",
                          "scans",
                          "images",
                          "messages"};
      st.counter_values = {c.commands_accepted,
                           c.commands_rejected,
                           node->badMessageCount(),
                           camera_rejected,
                           c.command_timeouts,
                           c.collisions[0],
                           c.collisions[1],
                           c.hazard_crossings,
                           c.scans,
                           c.images,
                           published};
      st.num_counters = static_cast<int32_t>(st.counter_names.size());
      node->publish(ch::kStatus, st);
      next_status += 1000000;
    }
    // Handle whatever arrived; when ahead of the wall clock, wait for messages until due.
    while (node->lcm().handleTimeout(0) > 0) {
    }
    if (speed > 0) {
      const auto target =
          wall0 +
          std::chrono::microseconds(static_cast<int64_t>(static_cast<double>(now - sim0) / speed));
      while (!tether::common::shutdownRequested()) {
        const auto left = target - std::chrono::steady_clock::now();
        if (left <= std::chrono::microseconds(0)) break;
        const int ms =
            static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(left).count());
        if (ms <= 0) {
          std::this_thread::sleep_for(left);
          break;
        }
        node->lcm().handleTimeout(std::min(ms, 100));
      }
    }
  }
  std::cerr << "tether-sim: stopped at sim time " << sim->time() << " s after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()
            << " s wall\n";
  return 0;
}
