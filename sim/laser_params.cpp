#include "sim/laser_params.h"

#include <stdexcept>

#include "common/param_reader.h"

namespace tether::sim {

LaserErrorParams laserDevicePreset(const std::string& device) {
  LaserErrorParams e;
  e.device = device;
  e.scan_skew = true;
  e.incidence_exponent = 0.5;  // shot-noise limited: echo power goes with cos(incidence)
  if (device == "accurange4000") {
    // The paper's scanner: "less than a centimetre variation regardless of the range"; at
    // 4096 samples per turn and 10 turns/s (41 kS/s, 12 m span) the AR4000 manual's table gives
    // output steps of about 0.4 in (AR4000 User's Manual LLL004001, section 11.2). Modulated-beam
    // ranging times the whole footprint: every surface in it merges into one reading. No source
    // gives the offset and per-beam bias, the footprint, dropouts or spurious returns: those
    // values are assumed.
    e.bias_sigma = 0.002;
    e.beam_bias_sigma = 0.001;
    e.noise_sigma = 0.0025;
    e.noise_per_m = 0.00015;
    e.divergence = 0.0005;
    e.exit_diameter = 0.0025;
    e.echo_separation = 1000.0;
    e.echo_threshold = 0.3;
    e.angular_jitter = 0.00044;  // one encoder count of 4096 per turn, uniform: 1.53 mrad / √12
    e.dropout = 0.001;
    e.spurious = 0.0002;
    e.resolution = 0.01;
    return e;
  }
  if (device == "sick_lms1xx") {
    // SICK LMS111/LMS151, the successor of the LMS200/291 that recorded the CARMEN logs (same
    // pulsed time of flight), common on research robots. SICK support note "Measurement errors
    // LMSxxx": systematic error ±30 mm, statistical error 12 mm (1σ), typical; the systematic
    // part is split as √(14² + 5²) ≈ 15 mm. Operating instructions 8012471, section 3.6.2: spot
    // "distance × 0.015 rad + 8 mm". Telegrams carry millimetres. Assumed: echoes separate
    // beyond 0.6 m (few-ns pulses overlap), the echo threshold, the angular jitter, dropouts and
    // spurious returns.
    e.bias_sigma = 0.014;
    e.beam_bias_sigma = 0.005;
    e.noise_sigma = 0.012;
    e.noise_per_m = 0.0;
    e.divergence = 0.015;
    e.exit_diameter = 0.008;
    e.echo_separation = 0.6;
    e.echo_threshold = 0.3;
    e.angular_jitter = 0.0002;
    e.dropout = 0.001;
    e.spurious = 0.0002;
    e.resolution = 0.001;
    return e;
  }
  throw std::invalid_argument("laser device '" + device +
                              "': expected 'accurange4000' or 'sick_lms1xx'");
}

std::vector<std::string> laserDeviceNames() { return {"accurange4000", "sick_lms1xx"}; }

std::vector<std::string> laserErrorSourceNames() {
  return {"range_bias", "range_noise", "footprint",        "angular_jitter",
          "scan_skew",  "dropouts",    "spurious_returns", "resolution"};
}

void switchOffLaserErrorSource(LaserErrorParams& e, const std::string& source) {
  if (source == "range_bias") {
    e.bias_sigma = e.beam_bias_sigma = 0.0;
  } else if (source == "range_noise") {
    e.noise_sigma = e.noise_per_m = e.incidence_exponent = 0.0;
  } else if (source == "footprint") {
    e.divergence = e.exit_diameter = 0.0;
  } else if (source == "angular_jitter") {
    e.angular_jitter = 0.0;
  } else if (source == "scan_skew") {
    e.scan_skew = false;
  } else if (source == "dropouts") {
    e.dropout = 0.0;
  } else if (source == "spurious_returns") {
    e.spurious = 0.0;
  } else if (source == "resolution") {
    e.resolution = 0.0;
  } else {
    std::string known;
    for (const auto& n : laserErrorSourceNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("laser error source '" + source + "': expected one of " + known);
  }
}

namespace {

void readErrors(common::ParamReader& r, LaserErrorParams& e) {
  std::string device = e.device;
  r.read("device", device);
  try {
    e = laserDevicePreset(device);
  } catch (const std::invalid_argument& ex) {
    r.fail("device", ex.what());
  }
  r.read("bias_sigma", e.bias_sigma, 0.0, 1.0);
  r.read("beam_bias_sigma", e.beam_bias_sigma, 0.0, 1.0);
  int seed = static_cast<int>(e.bias_seed);
  r.read("bias_seed", seed, 0, 1 << 30);
  e.bias_seed = static_cast<uint64_t>(seed);
  r.read("noise_sigma", e.noise_sigma, 0.0, 1.0);
  r.read("noise_per_m", e.noise_per_m, 0.0, 0.1);
  r.read("incidence_exponent", e.incidence_exponent, 0.0, 4.0);
  double div_mrad = 1000.0 * e.divergence;
  r.read("divergence_mrad", div_mrad, 0.0, 200.0);
  e.divergence = 1e-3 * div_mrad;
  r.read("exit_diameter", e.exit_diameter, 0.0, 0.2);
  r.read("echo_separation", e.echo_separation, 0.0, 1e6);
  r.read("echo_threshold", e.echo_threshold, 0.0, 1.0);
  double jitter_mrad = 1000.0 * e.angular_jitter;
  r.read("angular_jitter_mrad", jitter_mrad, 0.0, 100.0);
  e.angular_jitter = 1e-3 * jitter_mrad;
  r.read("scan_skew", e.scan_skew);
  r.read("dropout", e.dropout, 0.0, 1.0);
  r.read("spurious", e.spurious, 0.0, 1.0);
  r.read("resolution", e.resolution, 0.0, 1.0);
  if (r.has("off")) {
    const YAML::Node off = r.raw("off");
    if (!off.IsSequence()) r.fail("off", "must be a list of error source names");
    for (const auto& n : off) {
      try {
        switchOffLaserErrorSource(e, n.as<std::string>());
      } catch (const std::exception& ex) {
        r.fail("off", ex.what());
      }
    }
  }
}

}  // namespace

void readLaserParams(common::ParamReader& r, LaserParams& l) {
  r.read("beams", l.beams, 8, 1 << 20);
  double fov_deg = common::rad2deg(l.fov);
  r.read("fov_deg", fov_deg, 1.0, 360.0);
  l.fov = common::deg2rad(fov_deg);
  r.read("range_max", l.range_max, 0.1, 65.535);  // BASE_LASER carries millimetres in 16 bits
  r.read("range_min", l.range_min, 0.0, 10.0);
  r.read("sigma", l.sigma, 0.0, 1.0);
  r.read("rate_hz", l.rate_hz, 0.1, 1000.0);
  r.read("mount_height", l.mount_height, 0.0, 5.0);
  r.read("dropout", l.dropout, 0.0, 1.0);
  if (l.range_min >= l.range_max) r.fail("range_min", "must be below range_max");
  const bool enabled = l.errors.enabled;
  readErrors(r.child("realistic"), l.errors);
  l.errors.enabled = enabled;
}

}  // namespace tether::sim
