// tether-calibrate-helix: builds the helix tracker's look-up table (paper 1.4.2, footnote 1)
// from base-camera images of the explorer at known distances, rendered by the simulator in a
// world (the base camera model and the explorer's body are the world's), and writes it.
//
// For every distance of a geometric grid (steps of --step-ratio) it renders --per-distance
// images with the explorer at random headings and bearings within ±--bearing-spread of the
// optical axis, with the simulator's photometric noise, and averages the pattern measurements
// (HelixTracker::measurePattern). Then it runs the whole tracker with the new table on
// --validation fresh images between the grid's distances and stores the RMS errors of ρ, φ, θ
// per entry: the tracker's covariance. Distances where the pattern is found in fewer than 80%
// of the images end the table.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <vector>

#include "common/angle.h"
#include "common/param_reader.h"
#include "common/pose2.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_tracker.h"

namespace {

using tether::common::Pose2;
namespace sim = tether::sim;
namespace tr = tether::tracker;

struct Setup {
  sim::World world;
  Pose2 base;  // camera pose (pan 0)
  double gain_jitter = 0.08, offset_jitter = 6.0, noise = 2.0;
  double bearing_spread = 0.2;
};

// A base pose (the world's base start, turned and moved back along its heading if needed)
// from which the explorer can stand anywhere up to `reach` within ±spread of the optical axis.
Pose2 clearBase(const sim::World& w, double reach, double spread) {
  const Pose2 start = w.base_start;
  for (double back = 0.0; back <= 8.0 + 1e-9; back += 0.5) {
    for (int k = 0; k < 72; ++k) {
      const double th =
          start.theta + tether::common::deg2rad(5.0 * ((k + 1) / 2) * (k % 2 ? 1 : -1));
      const Eigen::Vector2d f(std::cos(th), std::sin(th));
      const Eigen::Vector2d o = start.translation() - back * f;
      if (w.roomAt(o) < 0 || w.clearance(o) < 0.4 || w.insideBox(o)) continue;
      bool ok = true;
      for (double a = -spread; a <= spread + 1e-9 && ok; a += spread / 8) {
        const Eigen::Vector2d d(std::cos(th + a), std::sin(th + a));
        ok = w.lineOfSight(o, o + (reach + 0.5) * d);
      }
      if (ok) return Pose2(o.x(), o.y(), th);
    }
  }
  throw std::runtime_error("world '" + w.name + "': no base pose near the base start with " +
                           std::to_string(reach) + " m of free line of sight; use --world");
}

cv::Mat render(const Setup& s, const Pose2& explorer, std::mt19937_64& rng) {
  sim::RobotBody b;
  b.pose = explorer;
  b.helix_target = true;
  b.radius = s.world.explorer.radius;
  b.height = s.world.explorer.body_height;
  std::normal_distribution<double> n(0.0, 1.0);
  sim::RenderEffects fx;
  fx.gain = std::clamp(1.0 + s.gain_jitter * n(rng), 0.6, 1.4);
  fx.offset = s.offset_jitter * n(rng);
  fx.noise_sigma = s.noise;
  return sim::renderCamera(s.world, s.base, s.world.base_camera, {b}, fx, &rng);
}

Pose2 randomExplorer(const Setup& s, double rho, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = s.base.theta + s.bearing_spread * u(rng);
  return Pose2(s.base.x + rho * std::cos(a), s.base.y + rho * std::sin(a),
               tether::common::kPi * u(rng));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-calibrate-helix: builds the helix tracker's row-to-distance look-up table from "
      "simulated base-camera images of the explorer at known distances"};
  std::string world_name = "hall", out = tr::HelixCalibration::defaultPath(), params_file;
  double min_d = 1.0, max_d = 8.0, step_ratio = 1.04, spread_deg = 12.0;
  int per_distance = 24, validation = 24;
  unsigned seed = 1;
  Setup s;
  app.add_option("--world", world_name, "world name or YAML path (camera model, background)")
      ->capture_default_str();
  app.add_option("--out", out, "table to write")->capture_default_str();
  app.add_option("--params", params_file, "helix tracker parameters (YAML mapping)");
  app.add_option("--min", min_d, "nearest distance, m")->capture_default_str();
  app.add_option("--max", max_d, "farthest distance, m")->capture_default_str();
  app.add_option("--step-ratio", step_ratio, "ratio between consecutive distances")
      ->capture_default_str()
      ->check(CLI::Range(1.001, 2.0));
  app.add_option("--per-distance", per_distance, "images averaged per table entry")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--validation", validation, "validation images per interval")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--bearing-spread", spread_deg, "explorer within ± this of the optical axis, deg")
      ->capture_default_str();
  app.add_option("--noise", s.noise, "per-pixel sensor noise, grey levels")->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    if (!(min_d > 0.3) || !(max_d > min_d)) {
      throw std::invalid_argument("--min must be > 0.3 m and --max above it, got " +
                                  std::to_string(min_d) + ", " + std::to_string(max_d));
    }
    tr::HelixTrackerParams params;
    if (!params_file.empty()) {
      auto r = tether::common::ParamReader::fromFile(params_file);
      params.read(r);
      r.finish();
    }
    s.world = sim::loadWorld(world_name);
    s.bearing_spread = tether::common::deg2rad(spread_deg);
    s.base = clearBase(s.world, max_d, s.bearing_spread);
    const auto& cam = s.world.base_camera;
    const auto ki = cam.intrinsics();
    const tether::common::CameraIntrinsics k{ki.fx, ki.fy, ki.cx, ki.cy};
    std::mt19937_64 rng(seed);
    std::cerr << "tether-calibrate-helix: world " << s.world.name << ", camera " << cam.width << "x"
              << cam.height << " at " << cam.height_m << " m, base at " << s.base.x << " "
              << s.base.y << " " << s.base.theta << ", seed " << seed << "\n";

    // 1. Measurements at known distances.
    const tr::HelixTracker raw(params);
    std::vector<double> grid;
    for (double d = min_d; d <= max_d * (1 + 1e-9); d *= step_ratio) grid.push_back(d);
    std::vector<tr::HelixCalibrationSample> samples;
    for (double d : grid) {
      int found = 0;
      std::vector<tr::HelixCalibrationSample> here;
      for (int i = 0; i < per_distance; ++i) {
        const cv::Mat img = render(s, randomExplorer(s, d, rng), rng);
        const auto m = raw.measurePattern(img, k);
        if (!m) continue;
        ++found;
        here.push_back({d, m->row_px, m->span_px});
      }
      std::fprintf(stderr, "  %.3f m: pattern in %d/%d images\n", d, found, per_distance);
      if (found < 0.8 * per_distance) {
        if (samples.empty()) continue;  // too near: start later
        break;                          // too far: the table ends here
      }
      samples.insert(samples.end(), here.begin(), here.end());
    }
    tr::HelixCalibration cal = tr::HelixCalibration::fromSamples(
        samples, cam.width, cam.height, k, raw.edgeMeanHeight(), raw.edgeSpan());
    std::fprintf(stderr, "  table %.3f .. %.3f m, %zu entries; camera height %.4f m (model %.4f)\n",
                 cal.minDistance(), cal.maxDistance(), cal.entries.size(), cal.camera_height,
                 cam.height_m);

    // 2. Validation with the whole tracker between the grid's distances.
    const tr::HelixTracker tracker(params, cal);
    const std::size_t ne = cal.entries.size();
    std::vector<double> se_rho(ne + 1, 0), se_phi(ne + 1, 0), se_th(ne + 1, 0);
    std::vector<int> cnt(ne + 1, 0), tried(ne + 1, 0);
    for (std::size_t i = 0; i + 1 < ne; ++i) {
      const double d = std::sqrt(cal.entries[i].distance * cal.entries[i + 1].distance);
      for (int j = 0; j < validation; ++j) {
        const Pose2 e = randomExplorer(s, d, rng);
        const cv::Mat img = render(s, e, rng);
        const auto truth = tether::common::tripletBetween(s.base, e);
        ++tried[i];
        const auto r = tracker.detect(img, k, 0.0);
        if (!r) continue;
        const auto& t = r.detection->triplet;
        se_rho[i] += std::pow(t.rho - truth.rho, 2);
        se_phi[i] += std::pow(tether::common::angleDiff(t.phi, truth.phi), 2);
        se_th[i] += std::pow(tether::common::angleDiff(t.theta, truth.theta), 2);
        ++cnt[i];
      }
    }
    // Entry i pools the intervals on either side of it (and their neighbours, for smoothness).
    for (std::size_t i = 0; i < ne; ++i) {
      double a = 0, b = 0, c = 0;
      int n = 0;
      for (int q = static_cast<int>(i) - 2; q <= static_cast<int>(i) + 1; ++q) {
        if (q < 0 || q + 1 >= static_cast<int>(ne)) continue;
        a += se_rho[q];
        b += se_phi[q];
        c += se_th[q];
        n += cnt[q];
      }
      if (n == 0) continue;
      cal.entries[i].sigma_rho = std::sqrt(a / n);
      cal.entries[i].sigma_phi = std::sqrt(b / n);
      cal.entries[i].sigma_theta = std::sqrt(c / n);
    }
    int all = 0, ok = 0;
    for (std::size_t i = 0; i + 1 < ne; ++i) {
      all += tried[i];
      ok += cnt[i];
      if (cnt[i] == 0) continue;
      std::fprintf(stderr,
                   "  validation %.3f m: %d/%d detected, rho %.1f cm, phi %.2f deg, "
                   "theta %.2f deg RMS\n",
                   std::sqrt(cal.entries[i].distance * cal.entries[i + 1].distance), cnt[i],
                   tried[i], 100 * std::sqrt(se_rho[i] / cnt[i]),
                   tether::common::rad2deg(std::sqrt(se_phi[i] / cnt[i])),
                   tether::common::rad2deg(std::sqrt(se_th[i] / cnt[i])));
    }
    cal.save(out);
    std::cerr << "tether-calibrate-helix: validation detected " << ok << "/" << all << "; wrote "
              << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-calibrate-helix: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
