#include "sim/camera_errors.h"

#include <cmath>
#include <stdexcept>

#include "common/angle.h"
#include "common/param_reader.h"
#include "sim/world.h"

namespace tether::sim {

using common::deg2rad;
using common::rad2deg;

bool CameraErrors::any() const {
  return distortion.any() || !principal_offset_px.isZero(0.0) || vignetting != 0.0 ||
         exposure.enabled || jpeg_quality > 0 || mount.any() || rocking.any() ||
         rolling_shutter_s != 0.0;
}

const std::vector<CameraErrorSource>& cameraErrorSources() {
  static const std::vector<CameraErrorSource> all = {
      CameraErrorSource::kDistortion, CameraErrorSource::kPrincipalPoint,
      CameraErrorSource::kVignetting, CameraErrorSource::kExposure,
      CameraErrorSource::kJpeg,       CameraErrorSource::kMount,
      CameraErrorSource::kRocking,    CameraErrorSource::kRollingShutter};
  return all;
}

const char* cameraErrorSourceName(CameraErrorSource source) {
  switch (source) {
    case CameraErrorSource::kDistortion:
      return "distortion";
    case CameraErrorSource::kPrincipalPoint:
      return "principal_point_offset_px";
    case CameraErrorSource::kVignetting:
      return "vignetting";
    case CameraErrorSource::kExposure:
      return "auto_exposure";
    case CameraErrorSource::kJpeg:
      return "jpeg_quality";
    case CameraErrorSource::kMount:
      return "mount_error";
    case CameraErrorSource::kRocking:
      return "rocking";
    case CameraErrorSource::kRollingShutter:
      return "rolling_shutter_s";
  }
  return "?";
}

CameraErrorSource cameraErrorSourceFromName(const std::string& name) {
  std::string known;
  for (CameraErrorSource s : cameraErrorSources()) {
    if (name == cameraErrorSourceName(s)) return s;
    known += std::string(known.empty() ? "" : ", ") + cameraErrorSourceName(s);
  }
  throw std::invalid_argument("camera error source '" + name + "': expected one of " + known);
}

void turnOff(CameraErrors& e, CameraErrorSource source) {
  const CameraErrors off;
  switch (source) {
    case CameraErrorSource::kDistortion:
      e.distortion = off.distortion;
      break;
    case CameraErrorSource::kPrincipalPoint:
      e.principal_offset_px.setZero();
      break;
    case CameraErrorSource::kVignetting:
      e.vignetting = 0.0;
      break;
    case CameraErrorSource::kExposure:
      e.exposure.enabled = false;
      break;
    case CameraErrorSource::kJpeg:
      e.jpeg_quality = 0;
      break;
    case CameraErrorSource::kMount:
      e.mount = off.mount;
      break;
    case CameraErrorSource::kRocking:
      e.rocking.floor_tilt = 0.0;
      e.rocking.per_image = 0.0;
      break;
    case CameraErrorSource::kRollingShutter:
      e.rolling_shutter_s = 0.0;
      break;
  }
}

namespace {

void mark(CameraErrors& e, CameraErrorSource s) { e.configured |= 1u << static_cast<int>(s); }

void readDeg(common::ParamReader& r, const std::string& key, double& rad, double max_deg) {
  double deg = rad2deg(rad);
  r.read(key, deg, -max_deg, max_deg);
  rad = deg2rad(deg);
}

}  // namespace

void readCameraErrors(common::ParamReader& r, CameraErrors& e) {
  if (r.has("distortion")) {
    mark(e, CameraErrorSource::kDistortion);
    common::ParamReader& d = r.child("distortion");
    d.read("k1", e.distortion.k1, -2.0, 2.0);
    d.read("k2", e.distortion.k2, -2.0, 2.0);
    d.read("p1", e.distortion.p1, -0.1, 0.1);
    d.read("p2", e.distortion.p2, -0.1, 0.1);
    d.read("k3", e.distortion.k3, -2.0, 2.0);
  }
  if (r.has("principal_point_offset_px")) {
    mark(e, CameraErrorSource::kPrincipalPoint);
    std::vector<double> v;
    r.read("principal_point_offset_px", v);
    if (v.size() != 2 || std::abs(v[0]) > 200 || std::abs(v[1]) > 200) {
      r.fail("principal_point_offset_px", "must be [du, dv] in pixels, each within 200");
    }
    e.principal_offset_px = {v[0], v[1]};
  }
  if (r.has("vignetting")) {
    mark(e, CameraErrorSource::kVignetting);
    r.read("vignetting", e.vignetting, 0.0, 0.9);
  }
  if (r.has("auto_exposure")) {
    mark(e, CameraErrorSource::kExposure);
    common::ParamReader& a = r.child("auto_exposure");
    e.exposure.enabled = true;
    a.read("enabled", e.exposure.enabled);
    a.read("target", e.exposure.target, 1.0, 254.0);
    a.read("step_ev", e.exposure.step_ev, 0.0, 2.0);
    a.read("min_gain", e.exposure.min_gain, 0.01, 1.0);
    a.read("max_gain", e.exposure.max_gain, 1.0, 100.0);
  }
  if (r.has("jpeg_quality")) {
    mark(e, CameraErrorSource::kJpeg);
    r.read("jpeg_quality", e.jpeg_quality, 0, 100);
  }
  if (r.has("mount_error")) {
    mark(e, CameraErrorSource::kMount);
    common::ParamReader& m = r.child("mount_error");
    m.read("x", e.mount.x, -0.2, 0.2);
    m.read("y", e.mount.y, -0.2, 0.2);
    m.read("z", e.mount.z, -0.2, 0.2);
    readDeg(m, "yaw_deg", e.mount.yaw, 10.0);
    readDeg(m, "pitch_deg", e.mount.pitch, 10.0);
    readDeg(m, "roll_deg", e.mount.roll, 10.0);
  }
  if (r.has("rocking")) {
    mark(e, CameraErrorSource::kRocking);
    common::ParamReader& k = r.child("rocking");
    readDeg(k, "floor_tilt_deg", e.rocking.floor_tilt, 10.0);
    k.read("wavelength_m", e.rocking.wavelength_m, 0.1, 100.0);
    readDeg(k, "per_image_deg", e.rocking.per_image, 10.0);
    k.read("seed", e.rocking.seed, 0, 1 << 30);
    if (e.rocking.floor_tilt < 0 || e.rocking.per_image < 0) {
      k.fail("floor_tilt_deg", "and per_image_deg must not be negative");
    }
  }
  if (r.has("rolling_shutter_s")) {
    mark(e, CameraErrorSource::kRollingShutter);
    r.read("rolling_shutter_s", e.rolling_shutter_s, 0.0, 1.0);
  }
}

CameraErrors realisticCameraErrors(int width, int /*height*/) {
  CameraErrors e;
  // The lens of OpenCV's sample calibration left_intrinsics.yml (opencv-doc examples/data: the
  // left camera of the left01..14.jpg stereo pair, 640x480, fx 536 px, i.e. a 62 deg lens like
  // ours; 13 views of a 9x6 board, 0.39 px RMS). Coefficients act on normalized coordinates.
  e.distortion = {-2.6637260909660682e-01, -3.8588898922304653e-02, 1.7831947042852964e-03,
                  -2.8122100441115472e-04, 2.3839153080878486e-01};
  // Its principal point lies (+22.8, -3.9) px from the centre of its 640x480 image.
  const double s = width / 640.0;
  e.principal_offset_px = {(342.28315473308373 - 319.5) * s, (235.57082909788173 - 239.5) * s};
  // Goldman and Chen (ICCV 2005) measure a 20 % fall-off from the centre to the corners.
  e.vignetting = 0.20;
  // Converged automatic exposure metering middle grey (18 % reflectance, 118 in sRGB) in the
  // 1/3-stop steps cameras set exposure in.
  e.exposure.enabled = true;
  // IJG libjpeg's default quality.
  e.jpeg_quality = 75;
  // The tolerance of a hand-made mount, 1 cm and 1 deg, each at its full size.
  e.mount = {0.01, -0.01, 0.01, deg2rad(1.0), deg2rad(-1.0), deg2rad(1.0)};
  // About 1 deg of tilt and roll per image: 0.8 deg from the floor, 0.6 deg per image.
  e.rocking.floor_tilt = deg2rad(0.8);
  e.rocking.per_image = deg2rad(0.6);
  // A rolling-shutter CMOS sensor read out over a 30 fps frame period.
  e.rolling_shutter_s = 1.0 / 30.0;
  return e;
}

namespace {

void applyTo(CameraErrors& e, const CameraErrors& target) {
  CameraErrors out = target;
  const CameraErrors& file = e;
  for (CameraErrorSource s : cameraErrorSources()) {
    if (!file.isConfigured(s)) continue;
    switch (s) {
      case CameraErrorSource::kDistortion:
        out.distortion = file.distortion;
        break;
      case CameraErrorSource::kPrincipalPoint:
        out.principal_offset_px = file.principal_offset_px;
        break;
      case CameraErrorSource::kVignetting:
        out.vignetting = file.vignetting;
        break;
      case CameraErrorSource::kExposure:
        out.exposure = file.exposure;
        break;
      case CameraErrorSource::kJpeg:
        out.jpeg_quality = file.jpeg_quality;
        break;
      case CameraErrorSource::kMount:
        out.mount = file.mount;
        break;
      case CameraErrorSource::kRocking:
        out.rocking = file.rocking;
        break;
      case CameraErrorSource::kRollingShutter:
        out.rolling_shutter_s = file.rolling_shutter_s;
        break;
    }
  }
  out.configured = file.configured;
  e = out;
}

}  // namespace

void applyCameraProfile(World& world, SensorProfile profile) {
  for (CameraModel* m : {&world.explorer_camera, &world.base_camera}) {
    const CameraErrors target = profile == SensorProfile::kIdeal
                                    ? CameraErrors{}
                                    : realisticCameraErrors(m->width, m->height);
    applyTo(m->errors, target);
  }
}

}  // namespace tether::sim
