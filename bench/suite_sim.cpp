// Suite `sim`: simulator costs on one core — ms per explorer (320x240) and base (640x480)
// camera frame, ms per 4096-beam laser scan, and how many times faster than real time the
// simulation loop runs (physics 100 Hz, odometry/truth 50 Hz, laser 10 Hz; and with cameras).
// Camera frames are timed for the world's cameras as loaded and, `*_realistic`, with every
// camera error source of the realistic profile on (lens, tilt, vignetting, exposure, JPEG).
// Frame and scan costs are CPU time of the calling thread with OpenCV on one thread, so that a
// loaded machine does not inflate them; the speed factors are wall time.
#include <chrono>
#include <ctime>
#include <iostream>
#include <opencv2/core.hpp>

#include "bench/suite_registry.h"
#include "common/image_codec.h"
#include "sim/camera_errors.h"
#include "sim/simulation.h"

namespace tether::bench {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double threadMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Runs `seconds` of simulation with the explorer driving arcs; cameras at the given rates
// (0: none). Returns simulated seconds per wall second.
double speedFactor(const sim::World& world, unsigned seed, double seconds, double explorer_cam_hz,
                   double base_cam_hz) {
  sim::SimulationOptions opt;
  opt.seed = seed;
  sim::Simulation s(world, opt);
  const int64_t ecam = explorer_cam_hz > 0 ? static_cast<int64_t>(1e6 / explorer_cam_hz) : 0;
  const int64_t bcam = base_cam_hz > 0 ? static_cast<int64_t>(1e6 / base_cam_hz) : 0;
  volatile double sink = 0;
  const auto t0 = Clock::now();
  int k = 0;
  while (s.time() < seconds) {
    if (k++ % 20 == 0) s.command(sim::RobotId::kExplorer, {0.3, (k / 200) % 2 ? 0.6 : -0.6});
    const auto ev = s.step();
    if (ev.odom_due) {
      sink = sink + s.takeOdometry(sim::RobotId::kBase).pose.x +
             s.takeOdometry(sim::RobotId::kExplorer).pose.x;
    }
    if (ev.laser_due) sink = sink + s.laserScan()[0];
    const int64_t t = s.utime() - opt.start_utime;
    // Sent as the driver sends it: the camera's own JPEG, else PNG.
    std::vector<uint8_t> jpeg;
    if (ecam && t % ecam == 0) {
      const cv::Mat img = s.renderExplorerCamera(&jpeg);
      sink = sink + (jpeg.empty() ? common::encodeImage(img, tether::image_t::PNG, s.utime()).size
                                  : static_cast<int>(jpeg.size()));
    }
    if (bcam && t % bcam == 0) {
      const cv::Mat img = s.renderBaseCamera(&jpeg);
      sink = sink + (jpeg.empty() ? common::encodeImage(img, tether::image_t::PNG, s.utime()).size
                                  : static_cast<int>(jpeg.size()));
    }
  }
  return seconds / (msSince(t0) / 1000.0);
}

nlohmann::json runSim(const BenchOptions& opt) {
  const std::string world_name = opt.world.empty() ? "two_rooms" : opt.world;
  const sim::World world = loadBenchWorld(world_name, opt);
  const int frames = opt.quick ? 20 : 200;
  const int scans = opt.quick ? 100 : 1000;
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Random camera poses inside the rooms, looking in random directions.
  const auto [lo, hi] = world.bounds();
  std::vector<common::Pose2> poses;
  while (static_cast<int>(poses.size()) < 64) {
    const Eigen::Vector2d p(lo.x() + u(rng) * (hi - lo).x(), lo.y() + u(rng) * (hi - lo).y());
    if (world.roomAt(p) >= 0 && world.clearance(p) > 0.3 && !world.insideBox(p)) {
      poses.emplace_back(p.x(), p.y(), 2 * common::kPi * u(rng));
    }
  }
  std::vector<sim::RobotBody> bodies(1);
  bodies[0].pose = world.explorer_start;
  bodies[0].helix_target = true;
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  volatile double sink = 0;

  nlohmann::json out;
  out["world"] = world_name;
  out["seed"] = opt.seed;
  const int cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  double t0 = threadMs();
  for (int i = 0; i < frames; ++i) {
    sink = sink + sim::renderCamera(world, poses[i % poses.size()], world.explorer_camera, bodies,
                                    fx, &rng)
                      .data[0];
  }
  out["render_ms_explorer"] = (threadMs() - t0) / frames;
  t0 = threadMs();
  for (int i = 0; i < frames / 4; ++i) {
    sink = sink +
           sim::renderCamera(world, poses[i % poses.size()], world.base_camera, bodies, fx, &rng)
               .data[0];
  }
  out["render_ms_base"] = (threadMs() - t0) / (frames / 4);
  sim::World real = world;
  sim::applyCameraProfile(real, sim::SensorProfile::kRealistic);
  t0 = threadMs();
  for (int i = 0; i < frames; ++i) {
    sink = sink +
           sim::renderCamera(real, poses[i % poses.size()], real.explorer_camera, bodies, fx, &rng)
               .data[0];
  }
  out["render_ms_explorer_realistic"] = (threadMs() - t0) / frames;
  t0 = threadMs();
  for (int i = 0; i < frames / 4; ++i) {
    sink =
        sink + sim::renderCamera(real, poses[i % poses.size()], real.base_camera, bodies, fx, &rng)
                   .data[0];
  }
  out["render_ms_base_realistic"] = (threadMs() - t0) / (frames / 4);
  t0 = threadMs();
  for (int i = 0; i < scans; ++i) {
    sink = sink + sim::simulateLaserScan(world, poses[i % poses.size()], {world.explorer_start},
                                         world.laser, &rng)[0];
  }
  out["laser_ms"] = (threadMs() - t0) / scans;
  cv::setNumThreads(cv_threads);
  const double seconds = opt.quick ? 30.0 : 300.0;
  std::cerr << "sim: speed factor over " << seconds << " s of simulation\n";
  out["max_speed_factor"] = speedFactor(world, opt.seed, seconds, 0.0, 0.0);
  // With an explorer capture every 0.5 s and a base camera frame every second (PNG encoded).
  out["max_speed_factor_with_cameras"] = speedFactor(world, opt.seed, seconds / 3, 2.0, 1.0);
  out["max_speed_factor_with_cameras_realistic"] =
      speedFactor(real, opt.seed, seconds / 3, 2.0, 1.0);
  out["frames"] = frames;
  out["scans"] = scans;
  return out;
}

const bool registered =
    registerSuite("sim", "ms per camera frame and laser scan; simulation speed factor", runSim);

}  // namespace
}  // namespace tether::bench
