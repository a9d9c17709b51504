#include "tracker/helix_calibration.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/angle.h"
#include "common/param_reader.h"

namespace tether::tracker {

namespace {

// Interpolates the distance for value v in a strictly decreasing column col(entries), linearly
// in 1/v (a fixed height's row offset, and the span, are proportional to 1/depth).
template <typename Col>
std::optional<double> interpolateInverse(const std::vector<HelixCalibrationEntry>& e, double v,
                                         Col col, double* slope) {
  if (e.size() < 2 || !(v > 0.0)) return std::nullopt;
  if (v > col(e.front()) || v < col(e.back())) return std::nullopt;
  // First entry whose value is <= v (values decrease along the table).
  std::size_t i = 1;
  while (i + 1 < e.size() && col(e[i]) > v) ++i;
  const double x0 = 1.0 / col(e[i - 1]), x1 = 1.0 / col(e[i]), x = 1.0 / v;
  const double w = (x - x0) / (x1 - x0);
  const double d0 = e[i - 1].distance, d1 = e[i].distance;
  if (slope) *slope = (d1 - d0) / (x1 - x0) * (-1.0 / (v * v));  // dρ/dv
  return d0 + w * (d1 - d0);
}

std::string fmt(double v, int precision) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

}  // namespace

HelixCalibration HelixCalibration::fromSamples(const std::vector<HelixCalibrationSample>& samples,
                                               int width, int height, const CameraIntrinsics& k,
                                               double pattern_mean_height, double pattern_span_m,
                                               bool rows_from_span) {
  std::vector<HelixCalibrationSample> s = samples;
  std::sort(s.begin(), s.end(),
            [](const auto& a, const auto& b) { return a.distance < b.distance; });
  HelixCalibration c;
  c.width = width;
  c.height = height;
  c.intrinsics = k;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < s.size();) {
    std::size_t j = i;
    HelixCalibrationEntry e;
    e.distance = s[i].distance;
    double row = 0.0, span = 0.0;
    while (j < s.size() && s[j].distance - s[i].distance < 1e-3) {
      row += s[j].row_px;
      span += s[j].span_px;
      num += s[j].row_px * s[j].span_px;
      den += s[j].span_px * s[j].span_px;
      ++j;
    }
    e.samples = static_cast<int>(j - i);
    e.row_px = row / e.samples;
    e.span_px = span / e.samples;
    c.entries.push_back(e);
    i = j;
  }
  if (c.entries.size() < 2) {
    throw std::invalid_argument("helix calibration: samples at " +
                                std::to_string(c.entries.size()) +
                                " distance(s), at least 2 needed");
  }
  // row = fy (h - z̄) / t and span = fy L / t at the same depth t, so row / span = (h - z̄) / L.
  c.camera_height = pattern_mean_height + pattern_span_m * num / den;
  if (rows_from_span) {
    // The caller fits the spans (averages of a few images may not decrease) and validates.
    for (auto& e : c.entries) e.row_px = e.span_px * num / den;
    return c;
  }
  c.validate("helix calibration from samples");
  return c;
}

std::optional<double> HelixCalibration::distanceFromRow(double row_px, double* slope) const {
  return interpolateInverse(
      entries, row_px, [](const auto& e) { return e.row_px; }, slope);
}

std::optional<double> HelixCalibration::distanceFromSpan(double span_px, double* slope) const {
  return interpolateInverse(
      entries, span_px, [](const auto& e) { return e.span_px; }, slope);
}

HelixCalibrationEntry HelixCalibration::at(double rho) const {
  if (entries.empty()) return {};
  if (rho <= entries.front().distance) return entries.front();
  if (rho >= entries.back().distance) return entries.back();
  std::size_t i = 1;
  while (entries[i].distance < rho) ++i;
  const auto& a = entries[i - 1];
  const auto& b = entries[i];
  const double w = (rho - a.distance) / (b.distance - a.distance);
  auto mix = [w](double x, double y) { return x + w * (y - x); };
  HelixCalibrationEntry e;
  e.distance = rho;
  e.row_px = mix(a.row_px, b.row_px);
  e.span_px = mix(a.span_px, b.span_px);
  e.sigma_rho = mix(a.sigma_rho, b.sigma_rho);
  e.sigma_phi = mix(a.sigma_phi, b.sigma_phi);
  e.sigma_theta = mix(a.sigma_theta, b.sigma_theta);
  e.samples = std::min(a.samples, b.samples);
  return e;
}

void HelixCalibration::validate(const std::string& source) const {
  auto fail = [&source](const std::string& what) {
    throw std::invalid_argument(source + ": " + what);
  };
  if (width <= 0 || height <= 0) {
    fail("camera size must be positive, got " + std::to_string(width) + "x" +
         std::to_string(height));
  }
  if (!(intrinsics.fx > 0) || !(intrinsics.fy > 0)) {
    fail("camera fx and fy must be positive, got fx " + fmt(intrinsics.fx, 6) + ", fy " +
         fmt(intrinsics.fy, 6));
  }
  if (!(camera_height > 0) || !std::isfinite(camera_height)) {
    fail("camera_height_m must be positive, got " + fmt(camera_height, 6));
  }
  if (entries.size() < 2) {
    fail("entries: at least 2 needed, got " + std::to_string(entries.size()));
  }
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const std::string at = "entries[" + std::to_string(i) + "]";
    if (!(e.distance > 0) || !(e.row_px > 0) || !(e.span_px > 0) || !std::isfinite(e.row_px) ||
        !std::isfinite(e.span_px) || !std::isfinite(e.distance)) {
      fail(at + ": distance_m, row_px and span_px must be positive, got " + fmt(e.distance, 6) +
           ", " + fmt(e.row_px, 6) + ", " + fmt(e.span_px, 6));
    }
    if (!(e.sigma_rho >= 0) || !(e.sigma_phi >= 0) || !(e.sigma_theta >= 0)) {
      fail(at + ": sigmas must be >= 0");
    }
    if (i > 0) {
      const auto& p = entries[i - 1];
      if (!(e.distance > p.distance)) {
        fail(at + ": distance_m " + fmt(e.distance, 6) + " not above the previous " +
             fmt(p.distance, 6) + " (entries must be in ascending distance)");
      }
      if (!(e.row_px < p.row_px) || !(e.span_px < p.span_px)) {
        fail(at + ": row_px " + fmt(e.row_px, 6) + " / span_px " + fmt(e.span_px, 6) +
             " not below the previous entry's " + fmt(p.row_px, 6) + " / " + fmt(p.span_px, 6) +
             " (they must decrease with distance)");
      }
    }
  }
}

std::string HelixCalibration::toYaml() const {
  std::ostringstream os;
  os << "# Helix tracker look-up table: pattern row (and span) in the image vs distance.\n"
     << "# Built by tether-calibrate-helix; see tracker/README.md.\n"
     << "format: " << kFormat << "\n"
     << "version: " << kVersion << "\n"
     << "camera: {width: " << width << ", height: " << height << ", fx: " << fmt(intrinsics.fx, 10)
     << ", fy: " << fmt(intrinsics.fy, 10) << ", cx: " << fmt(intrinsics.cx, 10)
     << ", cy: " << fmt(intrinsics.cy, 10) << "}\n";
  if (lens) {
    const auto& k = lens->intrinsics;
    const auto& d = lens->distortion;
    std::string src = lens->source;
    for (char& ch : src) {
      if (ch == '"' || ch == '\\' || ch == '\n') ch = '_';
    }
    os << "lens: {fx: " << fmt(k.fx, 10) << ", fy: " << fmt(k.fy, 10) << ", cx: " << fmt(k.cx, 10)
       << ", cy: " << fmt(k.cy, 10) << ", k1: " << fmt(d[0], 10) << ", k2: " << fmt(d[1], 10)
       << ", p1: " << fmt(d[2], 10) << ", p2: " << fmt(d[3], 10) << ", k3: " << fmt(d[4], 10)
       << ", source: \"" << src << "\"}\n";
  }
  os << "mount: {yaw_deg: " << fmt(common::rad2deg(mount.yaw), 6)
     << ", pitch_deg: " << fmt(common::rad2deg(mount.pitch), 6)
     << ", roll_deg: " << fmt(common::rad2deg(mount.roll), 6) << "}\n"
     << "tilt_sigma_deg: " << fmt(common::rad2deg(tilt_sigma), 5) << "\n"
     << "camera_forward_m: " << fmt(camera_forward, 5) << "\n"
     << "camera_height_m: " << fmt(camera_height, 7) << "\n"
     << "entries:\n";
  for (const auto& e : entries) {
    os << "  - {distance_m: " << fmt(e.distance, 7) << ", row_px: " << fmt(e.row_px, 8)
       << ", span_px: " << fmt(e.span_px, 8) << ", sigma_rho_m: " << fmt(e.sigma_rho, 4)
       << ", sigma_phi_rad: " << fmt(e.sigma_phi, 4)
       << ", sigma_theta_rad: " << fmt(e.sigma_theta, 4) << ", samples: " << e.samples << "}\n";
  }
  return os.str();
}

namespace {

// The optional blocks of version 2 (lens, mount, tilt_sigma_deg).
void readVersion2(common::ParamReader& r, HelixCalibration* c) {
  if (r.has("lens")) {
    common::ParamReader& l = r.child("lens");
    common::CameraCalibration cam;
    cam.width = c->width;
    cam.height = c->height;
    l.require("fx", cam.intrinsics.fx, 1e-6, 1e9);
    l.require("fy", cam.intrinsics.fy, 1e-6, 1e9);
    l.require("cx", cam.intrinsics.cx);
    l.require("cy", cam.intrinsics.cy);
    const char* keys[] = {"k1", "k2", "p1", "p2", "k3"};
    for (int i = 0; i < 5; ++i) l.require(keys[i], cam.distortion[i], -10.0, 10.0);
    l.read("source", cam.source);
    c->lens = cam;
  }
  if (r.has("mount")) {
    common::ParamReader& m = r.child("mount");
    double yaw = 0, pitch = 0, roll = 0;
    m.require("yaw_deg", yaw, -30.0, 30.0);
    m.require("pitch_deg", pitch, -30.0, 30.0);
    m.require("roll_deg", roll, -30.0, 30.0);
    c->mount = {common::deg2rad(yaw), common::deg2rad(pitch), common::deg2rad(roll)};
  }
  double tilt = 0.0;
  r.read("tilt_sigma_deg", tilt, 0.0, 30.0);
  c->tilt_sigma = common::deg2rad(tilt);
  r.read("camera_forward_m", c->camera_forward, -0.5, 0.5);
}

}  // namespace

HelixCalibration HelixCalibration::fromYaml(const std::string& text, const std::string& source) {
  common::ParamReader r = common::ParamReader::fromString(text, source);
  std::string format;
  r.require("format", format);
  if (format != kFormat) {
    r.fail("format", std::string("must be '") + kFormat + "', got '" + format + "'");
  }
  int version = 0;
  r.require("version", version);
  if (version != 1 && version != kVersion) {
    r.fail("version",
           "must be 1 or " + std::to_string(kVersion) + ", got " + std::to_string(version));
  }
  HelixCalibration c;
  if (!r.has("camera")) r.fail("camera", "is required but missing");
  common::ParamReader& cam = r.child("camera");
  cam.require("width", c.width, 1, 100000);
  cam.require("height", c.height, 1, 100000);
  cam.require("fx", c.intrinsics.fx, 1e-6, 1e9);
  cam.require("fy", c.intrinsics.fy, 1e-6, 1e9);
  cam.require("cx", c.intrinsics.cx);
  cam.require("cy", c.intrinsics.cy);
  if (version >= 2) readVersion2(r, &c);
  r.require("camera_height_m", c.camera_height, 1e-6, 100.0);
  if (!r.has("entries")) r.fail("entries", "is required but missing");
  for (common::ParamReader* e : r.list("entries")) {
    HelixCalibrationEntry x;
    e->require("distance_m", x.distance, 1e-6, 1e4);
    e->require("row_px", x.row_px, 1e-9, 1e6);
    e->require("span_px", x.span_px, 1e-9, 1e6);
    e->require("sigma_rho_m", x.sigma_rho, 0.0, 1e3);
    e->require("sigma_phi_rad", x.sigma_phi, 0.0, 10.0);
    e->require("sigma_theta_rad", x.sigma_theta, 0.0, 10.0);
    e->require("samples", x.samples, 0);
    c.entries.push_back(x);
  }
  r.finish();
  try {
    c.validate(source);
  } catch (const std::invalid_argument& e) {
    throw common::ParamError(e.what());
  }
  return c;
}

void HelixCalibration::save(const std::string& path) const {
  validate(path);
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << toYaml();
  if (!f) throw std::runtime_error(path + ": write failed");
}

HelixCalibration HelixCalibration::load(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw common::ParamError(path + ": cannot open helix calibration file");
  std::stringstream ss;
  ss << f.rdbuf();
  return fromYaml(ss.str(), path);
}

std::string HelixCalibration::defaultPath() { return TETHER_HELIX_CALIBRATION_DEFAULT; }

std::string HelixCalibration::realisticPath() { return TETHER_HELIX_CALIBRATION_REALISTIC; }

}  // namespace tether::tracker
