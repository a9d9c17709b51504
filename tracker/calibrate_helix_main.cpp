// tether-calibrate-helix: calibrates the base camera as mounted for the helix tracker and builds
// its look-up table (paper 1.4.2, footnote 1), from base-camera images of the explorer at known
// places rendered by the simulator in a world (the base camera model, its error sources under
// --profile, and the explorer's body are the world's), and writes it.
//
// 1. The mount: with the camera's lens calibration (--camera-calibration, the base camera's
//    tether-calibrate-camera file; none: an ideal pinhole), --mount-views images of the explorer
//    at random distances and bearings give the stripe pattern's centre and row slope; the
//    mount's yaw, pitch and roll and the camera height are fitted to them (helix_mount_fit.h).
// 2. The table: every image from here on is levelled (undistorted and rotated into the level
//    pinhole view, helix_levelling.h). For every distance of a geometric grid (steps of
//    --step-ratio) it renders --per-distance images with the explorer at random headings and
//    bearings within ±--bearing-spread of the optical axis and averages the pattern measurements
//    (HelixTracker::measurePattern). The rows' scatter about the span's prediction is the tilt
//    from image to image. Distances where the pattern is found in fewer than 80% of the images
//    end the table.
// 3. Validation: the whole tracker with the new table on --validation fresh images between the
//    grid's distances; the RMS errors of ρ, φ, θ per entry are the tracker's covariance.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

#include "common/angle.h"
#include "common/camera_calibration.h"
#include "common/param_reader.h"
#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "sim/camera_renderer.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_levelling.h"
#include "tracker/helix_mount_fit.h"
#include "tracker/helix_tracker.h"

namespace {

using tether::common::Pose2;
namespace sim = tether::sim;
namespace tr = tether::tracker;

struct Setup {
  sim::World world;
  Pose2 base;                          // camera pose (pan 0)
  tether::common::CameraIntrinsics k;  // nominal, of the images and of the level view
  std::optional<tether::common::CameraCalibration> lens;
  double gain_jitter = 0.08, offset_jitter = 6.0, noise = 2.0;
  double bearing_spread = 0.2;
  double floor_tilt = 0.0;  // rad, RMS slope of the floors the base will stand on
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
  const sim::RobotBody b = sim::robotBody(s.world.explorer, explorer, true);
  const sim::RenderEffects fx = sim::jitteredEffects(s.gain_jitter, s.offset_jitter, s.noise, rng);
  return sim::renderCamera(s.world, s.base, s.world.base_camera, {b}, fx, &rng);
}

Pose2 randomExplorer(const Setup& s, double rho, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = s.base.theta + s.bearing_spread * u(rng);
  return Pose2(s.base.x + rho * std::cos(a), s.base.y + rho * std::sin(a),
               tether::common::kPi * u(rng));
}

// Step 1: the mount's rotation and the camera height from views at random distances in
// [lo, hi] and bearings within the spread, measured in the lens-undistorted view.
tr::HelixMountFit calibrateMount(const Setup& s, const tr::HelixTracker& raw, int views, double lo,
                                 double hi, std::mt19937_64& rng) {
  const tr::HelixLevelling undistort(s.lens, {}, s.k, s.world.base_camera.width,
                                     s.world.base_camera.height);
  std::uniform_real_distribution<double> ud(lo, hi);
  std::vector<tr::HelixMountObservation> obs;
  for (int i = 0; i < views; ++i) {
    const Pose2 e = randomExplorer(s, ud(rng), rng);
    const auto m = raw.measurePattern(undistort(render(s, e, rng)), s.k);
    if (!m) continue;
    const Pose2 rel = s.base.between(e);
    obs.push_back(
        {rel.translation().norm(), std::atan2(rel.y, rel.x), m->bearing, m->row_px, m->row_slope});
  }
  const auto fit = tr::fitHelixMount(obs, s.k, raw.edgeMeanHeight(), raw.params().target.radius,
                                     raw.params().central_fraction, s.world.base_camera.height_m);
  std::fprintf(stderr,
               "  mount from %d/%d views: yaw %.3f, pitch %.3f, roll %.3f deg, camera height "
               "%.4f m; residual tilt %.3f deg, roll %.3f deg RMS\n",
               fit.observations, views, tether::common::rad2deg(fit.mount.yaw),
               tether::common::rad2deg(fit.mount.pitch), tether::common::rad2deg(fit.mount.roll),
               fit.camera_height, tether::common::rad2deg(fit.rms_row_rad),
               tether::common::rad2deg(fit.rms_slope_rad));
  return fit;
}

// A pinhole sees the span as A / (depth + B) + C (-B: the camera ahead of the pan axis, C: the
// edges' bias in pixels), depth the cylinder's surface the central columns see. Fitted to every
// sample, it gives the table's spans without the scatter of a few rocking images per entry;
// the rows follow from the spans at the fitted camera height.
void smoothSpans(const std::vector<tr::HelixCalibrationSample>& samples,
                 const tr::HelixTracker& raw, tr::HelixCalibration* cal) {
  const double r = raw.params().target.radius, cf = raw.params().central_fraction;
  double best = 1e300, best_a = 0, best_b = 0, best_c = 0;
  for (double b = -0.10; b <= 0.10 + 1e-12; b += 0.0005) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& x : samples) {
      const double u = 1.0 / (tr::helixCentralDepth(x.distance, r, cf) + b);
      sx += u;
      sy += x.span_px;
      sxx += u * u;
      sxy += u * x.span_px;
    }
    const double n = static_cast<double>(samples.size());
    const double a = (n * sxy - sx * sy) / (n * sxx - sx * sx), c = (sy - a * sx) / n;
    double sse = 0;
    for (const auto& x : samples) {
      const double e = x.span_px - a / (tr::helixCentralDepth(x.distance, r, cf) + b) - c;
      sse += e * e;
    }
    if (sse < best) std::tie(best, best_a, best_b, best_c) = std::make_tuple(sse, a, b, c);
  }
  const double ratio = (cal->camera_height - raw.edgeMeanHeight()) / raw.edgeSpan();
  cal->camera_forward = -best_b;
  for (auto& e : cal->entries) {
    e.span_px = best_a / (tr::helixCentralDepth(e.distance, r, cf) + best_b) + best_c;
    e.row_px = ratio * e.span_px;
  }
  std::fprintf(stderr, "  span = %.2f px m / (depth %+.4f m) %+.3f px, RMS %.3f px\n", best_a,
               best_b, best_c, std::sqrt(best / samples.size()));
}

// Step 2: the table from levelled views on the distance grid, and the tilt from image to image.
tr::HelixCalibration buildTable(const Setup& s, const tr::HelixTracker& raw,
                                const tr::HelixLevelling& level, const std::vector<double>& grid,
                                int per_distance, bool rows_from_span, std::mt19937_64& rng) {
  std::vector<tr::HelixCalibrationSample> samples;
  for (double d : grid) {
    int found = 0;
    std::vector<tr::HelixCalibrationSample> here;
    for (int i = 0; i < per_distance; ++i) {
      const auto m = raw.measurePattern(level(render(s, randomExplorer(s, d, rng), rng)), s.k);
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
  const auto& cam = s.world.base_camera;
  tr::HelixCalibration cal = tr::HelixCalibration::fromSamples(
      samples, cam.width, cam.height, s.k, raw.edgeMeanHeight(), raw.edgeSpan(), rows_from_span);
  // The row a level camera at that height would see for each sample's span; the rest is tilt.
  const double ratio = (cal.camera_height - raw.edgeMeanHeight()) / raw.edgeSpan();
  double se = 0;
  for (const auto& x : samples) se += std::pow(x.row_px - ratio * x.span_px, 2);
  if (rows_from_span) smoothSpans(samples, raw, &cal);
  cal.validate("tether-calibrate-helix table");
  const double per_image = std::atan(std::sqrt(se / samples.size()) / s.k.fy);
  // Where the base stands later, and whichever way it pans, the floor tilts it differently
  // from here: that adds to the tilt the rows must allow for.
  cal.tilt_sigma = std::hypot(per_image, s.floor_tilt);
  std::fprintf(stderr,
               "  table %.3f .. %.3f m, %zu entries; camera height %.4f m (model %.4f); tilt "
               "from image to image %.3f deg RMS, with the floors' %.3f deg\n",
               cal.minDistance(), cal.maxDistance(), cal.entries.size(), cal.camera_height,
               cam.height_m, tether::common::rad2deg(per_image),
               tether::common::rad2deg(cal.tilt_sigma));
  return cal;
}

// Step 3: the whole tracker on fresh views between the grid's distances; the sigmas per entry.
void validate(const Setup& s, const tr::HelixTrackerParams& params, int validation,
              std::mt19937_64& rng, tr::HelixCalibration* cal_out) {
  tr::HelixCalibration& cal = *cal_out;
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
      const auto r = tracker.detect(img, s.k, 0.0);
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
                 std::sqrt(cal.entries[i].distance * cal.entries[i + 1].distance), cnt[i], tried[i],
                 100 * std::sqrt(se_rho[i] / cnt[i]),
                 tether::common::rad2deg(std::sqrt(se_phi[i] / cnt[i])),
                 tether::common::rad2deg(std::sqrt(se_th[i] / cnt[i])));
  }
  std::cerr << "tether-calibrate-helix: validation detected " << ok << "/" << all << "\n";
}

// The command line.
struct Options {
  std::string world_name = "hall", out, params_file;
  std::string profile = "realistic", camera_calibration;
  std::vector<std::string> sensors_off;
  double min_d = 1.0, max_d = 8.0, step_ratio = 1.04, spread_deg = 12.0;
  double mount_min = 1.5, mount_max = 4.0;
  double floor_tilt_deg = 1.0, noise = 2.0;
  int per_distance = 24, validation = 24, mount_views = 120;
  bool assume_level = false;
  unsigned seed = 1;
};

void addOptions(CLI::App& app, Options* o) {
  app.add_option("--world", o->world_name, "world name or YAML path (camera model, background)")
      ->capture_default_str();
  app.add_option("--profile", o->profile, "sensor profile of the simulated base camera")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_option("--sensor-off", o->sensors_off,
                 "switch these error sources off on top of the profile (comma separated)")
      ->delimiter(',');
  app.add_option("--camera-calibration", o->camera_calibration,
                 "the base camera's lens calibration (tether-calibrate-camera); none: an ideal "
                 "pinhole with the nominal intrinsics");
  app.add_flag("--assume-level", o->assume_level,
               "take the mount as level (no rotation estimated or applied; for the ideal profile)");
  app.add_option("--floor-tilt", o->floor_tilt_deg,
                 "deg, RMS slope of the floors the base will stand on (uneven floors: about 1 deg),"
                 " beyond the one it is calibrated on; 0 with --assume-level")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--out", o->out,
                 "calibration to write (default: the shipped one of the profile, "
                 "tracker/helix_calibration_realistic.yaml or tracker/helix_calibration.yaml)");
  app.add_option("--params", o->params_file, "helix tracker parameters (YAML mapping)");
  app.add_option("--min", o->min_d, "nearest distance, m")->capture_default_str();
  app.add_option("--max", o->max_d, "farthest distance, m")->capture_default_str();
  app.add_option("--step-ratio", o->step_ratio, "ratio between consecutive distances")
      ->capture_default_str()
      ->check(CLI::Range(1.001, 2.0));
  app.add_option("--per-distance", o->per_distance, "images averaged per table entry")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--validation", o->validation, "validation images per interval")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  app.add_option("--mount-views", o->mount_views, "images for the mount's calibration")
      ->capture_default_str()
      ->check(CLI::Range(8, 100000));
  app.add_option("--mount-min", o->mount_min, "nearest distance of those images, m")
      ->capture_default_str();
  app.add_option("--mount-max", o->mount_max, "farthest distance of those images, m")
      ->capture_default_str();
  app.add_option("--bearing-spread", o->spread_deg,
                 "explorer within ± this of the optical axis, deg")
      ->capture_default_str();
  app.add_option("--noise", o->noise, "per-pixel sensor noise, grey levels")->capture_default_str();
  app.add_option("--seed", o->seed, "random seed")->capture_default_str();
}

void checkDistances(const Options& o) {
  if (!(o.min_d > 0.3) || !(o.max_d > o.min_d)) {
    throw std::invalid_argument("--min must be > 0.3 m and --max above it, got " +
                                std::to_string(o.min_d) + ", " + std::to_string(o.max_d));
  }
  if (!(o.mount_min > 0.5) || !(o.mount_max > o.mount_min)) {
    throw std::invalid_argument("--mount-min must be > 0.5 m and --mount-max above it, got " +
                                std::to_string(o.mount_min) + ", " + std::to_string(o.mount_max));
  }
}

tr::HelixTrackerParams readTrackerParams(const std::string& file) {
  tr::HelixTrackerParams params;
  if (!file.empty()) {
    auto r = tether::common::ParamReader::fromFile(file);
    params.read(r);
    r.finish();
  }
  return params;
}

// The world with its profile, the base's pose and the camera (nominal intrinsics, lens).
Setup makeSetup(const Options& o) {
  Setup s;
  s.noise = o.noise;
  s.world = sim::loadWorld(o.world_name);
  sim::applySensorProfile(s.world, sim::sensorProfileFromName(o.profile));
  sim::switchOffErrorSources(s.world, o.sensors_off);
  s.bearing_spread = tether::common::deg2rad(o.spread_deg);
  s.floor_tilt = o.assume_level ? 0.0 : tether::common::deg2rad(o.floor_tilt_deg);
  s.base = clearBase(s.world, o.max_d, s.bearing_spread);
  const auto& cam = s.world.base_camera;
  s.k = cam.intrinsics();
  if (!o.camera_calibration.empty()) {
    s.lens = tether::common::loadCalibration(o.camera_calibration);
    if (s.lens->width != cam.width || s.lens->height != cam.height) {
      throw std::invalid_argument(o.camera_calibration + ": calibration for " +
                                  std::to_string(s.lens->width) + "x" +
                                  std::to_string(s.lens->height) + ", the base camera is " +
                                  std::to_string(cam.width) + "x" + std::to_string(cam.height));
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-calibrate-helix: calibrates the mounted base camera (yaw, pitch, roll, height) and "
      "builds the helix tracker's distance look-up table from simulated base-camera images of "
      "the explorer at known places"};
  Options o;
  addOptions(app, &o);
  CLI11_PARSE(app, argc, argv);

  try {
    checkDistances(o);
    const tr::HelixTrackerParams params = readTrackerParams(o.params_file);
    const std::string out = !o.out.empty()         ? o.out
                            : o.profile == "ideal" ? tr::HelixCalibration::defaultPath()
                                                   : tr::HelixCalibration::realisticPath();
    const Setup s = makeSetup(o);
    const auto& cam = s.world.base_camera;
    std::mt19937_64 rng(o.seed);
    std::cerr << "tether-calibrate-helix: world " << s.world.name << " (" << o.profile
              << "), camera " << cam.width << "x" << cam.height << " at " << cam.height_m
              << " m, base at " << s.base.x << " " << s.base.y << " " << s.base.theta << ", lens "
              << (s.lens ? o.camera_calibration : "nominal pinhole") << ", seed " << o.seed << "\n";

    const tr::HelixTracker raw(params);
    tr::HelixMount mount;
    if (!o.assume_level) {
      mount = calibrateMount(s, raw, o.mount_views, o.mount_min, o.mount_max, rng).mount;
    }
    const tr::HelixLevelling level(s.lens, mount, s.k, cam.width, cam.height);
    std::vector<double> grid;
    for (double d = o.min_d; d <= o.max_d * (1 + 1e-9); d *= o.step_ratio) grid.push_back(d);
    // A camera that is not level on its mount rocks with its robot too: its rows scatter.
    tr::HelixCalibration cal =
        buildTable(s, raw, level, grid, o.per_distance, !o.assume_level, rng);
    cal.lens = s.lens;
    if (cal.lens && cal.lens->source.empty()) cal.lens->source = o.camera_calibration;
    cal.mount = mount;
    validate(s, params, o.validation, rng, &cal);
    cal.save(out);
    std::cerr << "tether-calibrate-helix: wrote " << out << "\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-calibrate-helix: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
