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
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "common/angle.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/laser_scan_lcm.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/message_validation.h"
#include "common/number_list.h"
#include "common/param_reader.h"
#include "common/shutdown_signal.h"
#include "common/status_message.h"
#include "occupancy/map_server_file.h"
#include "sim/chessboard_views.h"
#include "sim/floor_plan_export.h"
#include "sim/property_sensor.h"
#include "sim/scene_variants.h"
#include "sim/sensor_profile.h"
#include "sim/simulation.h"
#include "sim/top_down_map.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/property_reading_t.hpp"
#include "tether/status_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace ch = tether::common::channels;
using tether::common::Pose2;
using tether::sim::RobotId;
using tether::sim::Simulation;
using tether::sim::Stream;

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

// Every option of the program, as parsed.
struct Options {
  std::string world_name = "two_rooms", lcm_url, prefix, auth_key, snapshot, encoding_name = "png";
  std::string profile_name = "realistic";
  bool free_clocks = false;
  std::string scene = "mapped", chessboard_dir, chessboard_camera = "explorer";
  int chessboard_views = 20;
  double speed = 1.0, camera_rate = 0.0, duration = 0.0;
  uint64_t seed = 1;
  tether::sim::SimulationOptions opt;
  std::string floor_plan_dir;
  double floor_plan_resolution = 0.05;
  std::vector<std::string> sensors_off;
  // A resumed world (tether-session --resume): its clock and the robots' true poses.
  int64_t resume_utime = 0;
  std::string base_start, explorer_start;
};

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--world", o.world_name,
                 "world name (sim/worlds/NAME.yaml) or path to a world file")
      ->capture_default_str();
  app.add_option("--speed", o.speed, "simulation seconds per wall second; 0: as fast as possible")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of every random stream (reported in STATUS)")
      ->capture_default_str();
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or udpm default)");
  app.add_option("--prefix", o.prefix, "prefix of every channel name");
  app.add_option("--auth-key", o.auth_key,
                 "key file authenticating the command channels (default: $TETHER_AUTH_KEY; "
                 "common/message_auth.h)");
  app.add_option("--snapshot", o.snapshot,
                 "write DIR/map.png, DIR/explorer_camera.png, DIR/base_camera.png and exit");
  app.add_option("--export-floor-plan", o.floor_plan_dir,
                 "write the world's free space as a map-server floor plan (DIR/WORLD.yaml and "
                 "DIR/WORLD.pgm: walls and boxes occupied, the reachable floor free) and exit");
  app.add_option("--floor-plan-resolution", o.floor_plan_resolution,
                 "m per cell of --export-floor-plan")
      ->check(CLI::Range(0.005, 1.0))
      ->capture_default_str();
  app.add_option("--scene", o.scene,
                 "scene of the world: mapped (as its file describes it), changed or another "
                 "variant the world declares (sim/worlds/README.md)")
      ->capture_default_str();
  app.add_option("--chessboard-images", o.chessboard_dir,
                 "write images of a calibration chessboard held in front of a camera into DIR "
                 "(for tether-calibrate-camera) and exit");
  app.add_option("--chessboard-camera", o.chessboard_camera, "camera of --chessboard-images")
      ->check(CLI::IsMember({"explorer", "base"}))
      ->capture_default_str();
  app.add_option("--chessboard-views", o.chessboard_views, "images of --chessboard-images")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--camera-rate", o.camera_rate,
                 "also stream EXPLORER_CAMERA at this rate (Hz of sim time; 0: only on request)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--duration", o.duration,
                 "end after this many simulation seconds (0: run until signalled)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_option("--resume-at", o.resume_utime,
                 "continue the world of an interrupted session: its clock starts at this "
                 "simulation time (us, from the session's log), the robots at --base-start and "
                 "--explorer-start, the sensors' noise drawn afresh, the robots' clocks as they "
                 "were")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 53));
  app.add_option("--base-start", o.base_start,
                 "X,Y,THETA_DEG: the base's true pose at the start (default: the world's)");
  app.add_option("--explorer-start", o.explorer_start,
                 "X,Y,THETA_DEG: the explorer's true pose at the start (default: the world's)");
  app.add_option("--image-encoding", o.encoding_name,
                 "gray8, png or jpeg (a camera that compresses itself always sends its JPEG)")
      ->capture_default_str();
  app.add_option("--physics-rate", o.opt.physics_rate_hz, "physics steps per simulation second")
      ->check(CLI::Range(10.0, 10000.0))
      ->capture_default_str();
  app.add_option("--odom-rate", o.opt.odom_rate_hz,
                 "odometry and truth messages per simulation second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--profile", o.profile_name,
                 "sensor profile: realistic (error sources of real devices, drivers' latency, "
                 "robot clocks) or ideal (exact geometry, for tests)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_flag("--free-clocks", o.free_clocks,
               "realistic: the robots' clocks are not synchronised (offset and drift of the "
               "world's timing.free_*)");
  app.add_option("--sensor-off", o.sensors_off,
                 "switch these error sources off on top of the profile (comma separated: laser, "
                 "timing or a camera source, e.g. rocking; see tether-bench error_sources)")
      ->delimiter(',');
}

// X,Y,THETA_DEG; throws std::invalid_argument naming the option.
tether::common::Pose2 startPose(const std::string& text, const std::string& option) {
  const auto v = tether::common::parseNumberList(text, 3, option);
  return {v[0], v[1], tether::common::deg2rad(v[2])};
}

// The world with the profile, switches and scene the options ask for; throws on bad input.
std::unique_ptr<Simulation> makeSimulation(const Options& o) {
  tether::sim::World world = tether::sim::loadWorld(o.world_name);
  tether::sim::applySensorProfile(world, tether::sim::sensorProfileFromName(o.profile_name));
  tether::sim::switchOffErrorSources(world, o.sensors_off);
  if (o.free_clocks) world.timing.synchronised = false;
  tether::sim::applyScene(world, o.scene);
  if (!o.base_start.empty()) world.base_start = startPose(o.base_start, "--base-start");
  if (!o.explorer_start.empty())
    world.explorer_start = startPose(o.explorer_start, "--explorer-start");
  return std::make_unique<Simulation>(std::move(world), o.opt);
}

// --snapshot, --export-floor-plan, --chessboard-images: write files and exit with the code
// returned; nothing when none is asked for.
std::optional<int> writeFilesAndExit(Simulation& sim, const Options& o) {
  if (!o.snapshot.empty()) return writeSnapshot(sim, o.snapshot);
  if (!o.floor_plan_dir.empty()) {
    try {
      const auto& w = sim.world();
      std::cout << "tether-sim: wrote "
                << tether::occupancy::saveMapServerFile(
                       tether::sim::worldFloorPlan(w, o.floor_plan_resolution), o.floor_plan_dir,
                       w.name)
                << "\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "tether-sim: " << e.what() << "\n";
      return 1;
    }
  }
  if (!o.chessboard_dir.empty()) {
    try {
      return writeChessboardImages(sim, o.chessboard_dir, o.chessboard_camera, o.chessboard_views,
                                   o.seed);
    } catch (const std::exception& e) {
      std::cerr << "tether-sim: " << e.what() << "\n";
      return 2;
    }
  }
  return std::nullopt;
}

// The simulator on the bus: obeys commands and camera requests, publishes the sensors through
// the drivers' timing, paces simulation time against the wall clock.
class SimProcess {
 public:
  SimProcess(Simulation& sim, tether::common::LcmNode& node, const Options& o, int8_t encoding)
      : sim_(sim),
        node_(node),
        o_(o),
        encoding_(encoding),
        timing_(sim.world().timing, o.seed * 7919 + 5, sim.options().start_utime) {
    uint64_t k = 0;
    for (const auto& f : sim.world().fields) {
      property_sensors_.emplace_back(f, o.seed * 104729 + 11 * ++k, sim.utime());
    }
  }

  void printBanner() const {
    std::cerr << "tether-sim: world '" << sim_.world().name << "' (" << sim_.world().source
              << "), scene " << sim_.world().scene << ", seed " << o_.seed << ", profile "
              << o_.profile_name << ", speed " << o_.speed << ", LCM " << node_.url()
              << ", prefix '" << o_.prefix << "'\n";
    if (sim_.world().timing.enabled) {
      std::cerr << "tether-sim: explorer clock " << 1e3 * timing_.explorerClockOffset(sim_.utime())
                << " ms off the base's"
                << (sim_.world().timing.synchronised ? " (synchronised)" : "") << "\n";
    }
  }

  void subscribe() {
    auto on_cmd = [&](RobotId id) {
      return [&sim = sim_, id](const tether::velocity_cmd_t& m, const std::string&) {
        if (m.stop) {
          sim.stop(id);
          return;
        }
        sim.command(id, {m.v, m.omega});  // rejects and counts NaN and absurd speeds
      };
    };
    node_.subscribe<tether::velocity_cmd_t>(
        ch::kBaseCmd, on_cmd(RobotId::kBase),
        tether::common::validateMessage<tether::velocity_cmd_t>);
    node_.subscribe<tether::velocity_cmd_t>(
        ch::kExplorerCmd, on_cmd(RobotId::kExplorer),
        tether::common::validateMessage<tether::velocity_cmd_t>);
    node_.subscribe<tether::camera_request_t>(
        ch::kCameraRequest,
        [this](const tether::camera_request_t& m, const std::string&) { onCameraRequest(m); },
        tether::common::validateMessage<tether::camera_request_t>);
  }

  int run() {
    const auto wall0 = std::chrono::steady_clock::now();
    const int64_t sim0 = sim_.utime();
    const int64_t camera_period =
        o_.camera_rate > 0 ? static_cast<int64_t>(std::llround(1e6 / o_.camera_rate)) : 0;
    int64_t next_camera = sim0 + camera_period;
    int64_t next_status = sim0;
    while (!tether::common::shutdownRequested()) {
      if (o_.duration > 0 && 1e-6 * static_cast<double>(sim_.utime() - sim0) >= o_.duration) break;
      const tether::sim::StepEvents ev = sim_.step();
      const int64_t now = sim_.utime();
      if (ev.truth_due) publishTruth(now);
      if (ev.odom_due) queueOdometry();
      if (ev.laser_due) queueLaser(now);
      publishProperties(now);
      if (camera_period > 0 && now >= next_camera) {
        publishImage(RobotId::kExplorer, -1);
        next_camera += camera_period;
      }
      while (!jobs_.empty()) {
        publishImage(jobs_.front().camera, jobs_.front().request_id);
        jobs_.pop_front();
      }
      published_ += outbox_.sendDue(now);
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      if (now >= next_status) {
        publishStatus(now, wall_s);
        next_status += 1000000;
      }
      keepPace(wall0, now - sim0);
    }
    std::cerr << "tether-sim: stopped at sim time " << sim_.time() << " s after "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()
              << " s wall\n";
    return 0;
  }

 private:
  void onCameraRequest(const tether::camera_request_t& m) {
    RobotId cam;
    if (m.camera == "base") {
      cam = RobotId::kBase;
    } else if (m.camera == "explorer") {
      cam = RobotId::kExplorer;
    } else {
      ++camera_rejected_;
      return;
    }
    if (m.action != tether::camera_request_t::CAPTURE) {
      if (cam != RobotId::kBase) {  // the explorer camera has no pan head
        ++camera_rejected_;
        return;
      }
      sim_.setPan(m.pan);
    }
    if (m.action != tether::camera_request_t::SET_PAN) jobs_.push_back({cam, m.request_id});
  }

  void publishImage(RobotId cam, int64_t request_id) {
    const bool base = cam == RobotId::kBase;
    std::vector<uint8_t> jpeg;
    const cv::Mat img = base ? sim_.renderBaseCamera(&jpeg) : sim_.renderExplorerCamera(&jpeg);
    // A camera driver reports the nominal intrinsics; calibrations come from files.
    const auto k = (base ? sim_.world().base_camera : sim_.world().explorer_camera).intrinsics();
    const double pan = base ? sim_.pan() : 0.0;
    const auto d =
        timing_.deliver(base ? Stream::kBaseCamera : Stream::kExplorerCamera, sim_.utime());
    auto m = std::make_shared<tether::image_t>(
        jpeg.empty() ? tether::common::encodeImage(img, encoding_, d.stamp, k, pan, request_id)
                     : tether::common::jpegImageMessage(jpeg, img.cols, img.rows, d.stamp, k, pan,
                                                        request_id));
    outbox_.add(d.publish_utime, [&node = node_, m, base] {
      node.publish(base ? ch::kBaseCamera : ch::kExplorerCamera, *m);
    });
  }

  // Truth is simulation time, published at once (no driver between).
  void publishTruth(int64_t now) {
    tether::truth_t t;
    t.utime = now;
    t.num_robots = 2;
    t.names = {"base", "explorer"};
    t.poses = {tether::common::toLcm(sim_.truePose(RobotId::kBase)),
               tether::common::toLcm(sim_.truePose(RobotId::kExplorer))};
    node_.publish(ch::kTruth, t);
    ++published_;
  }

  void queueOdometry() {
    for (RobotId id : {RobotId::kBase, RobotId::kExplorer}) {
      const auto s = sim_.takeOdometry(id);
      const bool base = id == RobotId::kBase;
      const auto d =
          timing_.deliver(base ? Stream::kBaseOdometry : Stream::kExplorerOdometry, s.utime);
      tether::odometry_t m;
      m.utime = d.stamp;
      m.pose = tether::common::toLcm(s.pose);
      m.d_left = s.d_left;
      m.d_right = s.d_right;
      m.v = s.v;
      m.omega = s.omega;
      m.distance = s.distance;
      outbox_.add(d.publish_utime, [&node = node_, m, base] {
        node.publish(base ? ch::kBaseOdom : ch::kExplorerOdom, m);
      });
    }
  }

  // Stamped with the explorer's clock, as its sensor driver would; published at once.
  void publishProperties(int64_t now) {
    for (auto& sensor : property_sensors_) {
      if (!sensor.due(now)) continue;
      const auto r = sensor.read(sim_.truePose(RobotId::kExplorer).translation(), now);
      tether::property_reading_t m;
      m.utime = timing_.clock(Stream::kExplorerOdometry, r.utime);
      m.name = sensor.field().name;
      m.units = sensor.field().units;
      m.value = r.value;
      m.sigma = r.sigma;
      node_.publish(ch::kProperty, m);
      ++published_;
    }
  }

  void queueLaser(int64_t now) {
    // Stamped with beam 0's time; published once the last beam is in.
    const auto d = timing_.deliver(Stream::kBaseLaser, sim_.laserScanStartUtime(), now);
    const auto& laser = sim_.world().laser;
    tether::common::LaserScanMetres scan;
    scan.utime = d.stamp;
    scan.angle_min = static_cast<float>(tether::sim::laserAngleMin(laser));
    scan.angle_increment = static_cast<float>(tether::sim::laserIncrement(laser));
    scan.range_min = static_cast<float>(laser.range_min);
    scan.range_max = static_cast<float>(laser.range_max);
    scan.ranges = sim_.laserScan();
    auto m = std::make_shared<tether::laser_scan_t>(tether::common::laserScanMessage(scan));
    outbox_.add(d.publish_utime, [&node = node_, m] { node.publish(ch::kBaseLaser, *m); });
  }

  void publishStatus(int64_t now, double wall_s) {
    const auto& c = sim_.counters();
    std::ostringstream detail;
    detail << "world " << sim_.world().name << " scene " << sim_.world().scene << " seed "
           << o_.seed << " speed " << o_.speed << " achieved "
           << (wall_s > 0 ? sim_.time() / wall_s : 0.0) << " profile " << o_.profile_name;
    std::map<std::string, int64_t> counters = {{"commands_accepted", c.commands_accepted},
                                               {"commands_rejected", c.commands_rejected},
                                               {"bad_messages", node_.badMessageCount()},
                                               {"camera_requests_rejected", camera_rejected_},
                                               {"command_timeouts", c.command_timeouts},
                                               {"collisions_base", c.collisions[0]},
                                               {"collisions_explorer", c.collisions[1]},
                                               {"hazard_crossings", c.hazard_crossings},
                                               {"scans", c.scans},
                                               {"images", c.images},
                                               {"messages", published_}};
    counters.merge(tether::common::rejectCounters(node_));
    node_.publish(ch::kStatus, tether::common::makeStatus(now, "sim", "running", detail.str(),
                                                          static_cast<int>(sim_.time()),
                                                          static_cast<int>(o_.duration), counters));
  }

  // Handle whatever arrived; when ahead of the wall clock, wait for messages until due.
  void keepPace(std::chrono::steady_clock::time_point wall0, int64_t sim_elapsed_us) {
    while (node_.lcm().handleTimeout(0) > 0) {
    }
    if (o_.speed > 0) {
      const auto target = wall0 + std::chrono::microseconds(static_cast<int64_t>(
                                      static_cast<double>(sim_elapsed_us) / o_.speed));
      while (!tether::common::shutdownRequested()) {
        const auto left = target - std::chrono::steady_clock::now();
        if (left <= std::chrono::microseconds(0)) break;
        const int ms =
            static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(left).count());
        if (ms <= 0) {
          std::this_thread::sleep_for(left);
          break;
        }
        node_.lcm().handleTimeout(std::min(ms, 100));
      }
    }
  }

  Simulation& sim_;
  tether::common::LcmNode& node_;
  const Options& o_;
  const int8_t encoding_;
  tether::sim::DriverTiming timing_;
  int64_t camera_rejected_ = 0;
  std::deque<CameraJob> jobs_;
  Outbox outbox_;
  std::vector<tether::sim::PropertySensor> property_sensors_;
  int64_t published_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-sim: simulated laser, cameras and wheel bases of the base and explorer robots"};
  Options o;
  addOptions(app, o);
  CLI11_PARSE(app, argc, argv);
  // A resumed world draws its noise afresh; the robots' clocks (DriverTiming) stay the same.
  o.opt.seed =
      o.resume_utime > 0 ? o.seed * 1000003 + static_cast<uint64_t>(o.resume_utime) : o.seed;
  o.opt.resume_utime = o.resume_utime;
  o.opt.truth_rate_hz = o.opt.odom_rate_hz;

  int8_t encoding = 0;
  std::unique_ptr<Simulation> sim;
  try {
    encoding = tether::common::encodingFromName(o.encoding_name);
    sim = makeSimulation(o);
  } catch (const std::exception& e) {
    std::cerr << "tether-sim: " << e.what() << "\n";
    return 2;
  }
  if (const auto rc = writeFilesAndExit(*sim, o)) return *rc;

  tether::common::installShutdownHandlers();
  std::unique_ptr<tether::common::LcmNode> node;
  try {
    node = std::make_unique<tether::common::LcmNode>(o.lcm_url, o.prefix, o.auth_key);
  } catch (const std::exception& e) {
    std::cerr << "tether-sim: " << e.what() << "\n";
    return 2;
  }
  SimProcess process(*sim, *node, o, encoding);
  process.printBanner();
  process.subscribe();
  return process.run();
}
