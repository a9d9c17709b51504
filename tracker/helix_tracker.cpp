#include "tracker/helix_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace tether::tracker {

using common::kPi;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Standard deviation of a uniformly quantised row (±0.5 px).
constexpr double kQuantSigma = 0.2887;

enum Label : uint8_t { kUnknown = 0, kLight = 1, kDark = 2 };

// How far a candidate got; the reason reported is the furthest stage's.
int stageOf(const std::string& reason) {
  static const char* order[] = {"too_few_columns", "width",    "out_of_range",
                                "span_mismatch",   "no_helix", "helix_inconsistent"};
  for (int i = 0; i < 6; ++i) {
    if (reason == order[i]) return i;
  }
  return -1;
}

}  // namespace

struct HelixTracker::Planes {
  cv::Mat img, mx, mn;  // transposed: row u is image column u
};

struct HelixTracker::Run {
  Label label;
  int j0, j1;          // first and last pixel (rows)
  double top, bottom;  // sub-pixel edges (row of the boundary), NaN if undefined
};

struct HelixTracker::ColumnFit {
  int u = 0;
  double p = 0, s = 0;  // row = p - s z
  double vmean = 0;     // mean edge row
  double rms = 0;       // px
};

struct HelixTracker::Pattern {
  std::vector<ColumnFit> fits;  // ascending u
  HelixPatternMeasurement m;
  double scale = 0;  // px per m at the central columns (axis-corrected)
};

void HelixTrackerParams::read(common::ParamReader& r) {
  r.read("threshold_half_window", threshold_half_window, 2, 200);
  r.read("min_contrast", min_contrast, 1.0, 255.0);
  r.read("max_edge_residual", max_edge_residual, 0.05, 10.0);
  r.read("min_stripe_px", min_stripe_px, 0.1, 100.0);
  r.read("min_columns", min_columns, 2, 10000);
  r.read("max_row_jump", max_row_jump, 0.1, 100.0);
  r.read("max_scale_jump", max_scale_jump, 0.0, 1.0);
  r.read("min_width_ratio", min_width_ratio, 0.0, 10.0);
  r.read("max_width_ratio", max_width_ratio, 0.0, 10.0);
  r.read("central_fraction", central_fraction, 0.05, 1.0);
  r.read("max_span_disagreement", max_span_disagreement, 0.0, 10.0);
  r.read("helix_band_tolerance", helix_band_tolerance, 0.0, 10.0);
  r.read("min_helix_columns", min_helix_columns, 1, 10000);
  r.read("max_helix_spread", max_helix_spread, 0.0, kPi);
  r.read("max_azimuth_offset", max_azimuth_offset, 0.0, 0.5 * kPi);
  r.read("max_tilt", max_tilt, 0.0, 0.5);
  if (min_width_ratio >= max_width_ratio) {
    r.fail("min_width_ratio", "must be below max_width_ratio");
  }
}

HelixTracker::HelixTracker(const HelixTrackerParams& p, std::optional<HelixCalibration> cal)
    : p_(p), cal_(std::move(cal)) {
  if (p_.target.stripes.size() < 2) {
    throw std::invalid_argument("HelixTracker: the target needs at least 2 stripes");
  }
  auto st = p_.target.stripes;
  std::sort(st.begin(), st.end(), [](const auto& a, const auto& b) { return a[0] > b[0]; });
  for (std::size_t i = 0; i < st.size(); ++i) {
    edge_z_.push_back(st[i][1]);
    if (i + 1 < st.size()) edge_z_.push_back(st[i][0]);  // the bottom stripe's lower edge: no
  }
  double sum = 0;
  for (double z : edge_z_) sum += z;
  edge_mean_ = sum / edge_z_.size();
  for (double z : edge_z_) edge_szz_ += (z - edge_mean_) * (z - edge_mean_);
  for (const auto& s : p_.target.stripes)
    thinnest_stripe_ = std::min(thinnest_stripe_, s[1] - s[0]);
  if (cal_) {
    cal_->validate("HelixTracker calibration");
    levelling_ =
        HelixLevelling(cal_->lens, cal_->mount, cal_->intrinsics, cal_->width, cal_->height);
  }
}

std::optional<double> HelixTracker::azimuthOffset(double d, double r, double delta, double* range) {
  const double sd = d * std::sin(delta);
  if (std::abs(sd) > r || d <= r) return std::nullopt;
  // Law of sines in (camera, centre, hit point): the angle at the centre between the direction
  // to the camera and the hit point is asin(d sin δ / r) − δ, on the side opposite to δ.
  const double q = std::asin(sd / r);
  if (range) *range = d * std::cos(delta) - std::sqrt(r * r - sd * sd);
  return delta - q;
}

HelixTracker::Planes HelixTracker::prepare(const cv::Mat& gray) const {
  Planes pl;
  cv::transpose(gray, pl.img);
  const cv::Mat kernel = cv::Mat::ones(1, 2 * p_.threshold_half_window + 1, CV_8U);
  cv::dilate(pl.img, pl.mx, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::erode(pl.img, pl.mn, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  return pl;
}

void HelixTracker::columnRuns(const Planes& pl, int u, int j_begin, std::vector<Run>* runs) const {
  runs->clear();
  const uint8_t* I = pl.img.ptr<uint8_t>(u);
  const uint8_t* mx = pl.mx.ptr<uint8_t>(u);
  const uint8_t* mn = pl.mn.ptr<uint8_t>(u);
  const int H = pl.img.cols;
  const int min_c = static_cast<int>(std::ceil(p_.min_contrast));
  auto labelAt = [&](int j) -> Label {
    const int c = mx[j] - mn[j];
    if (c < min_c) return kUnknown;
    return 2 * I[j] < mx[j] + mn[j] ? kDark : kLight;
  };
  j_begin = std::clamp(j_begin, 0, H - 1);
  Label prev = labelAt(j_begin);
  Run cur{prev, j_begin, j_begin, kNaN, kNaN};
  for (int j = j_begin + 1; j < H; ++j) {
    const Label l = labelAt(j);
    if (l == prev) continue;
    // Boundary between rows j-1 and j.
    double edge = kNaN;
    if (prev != kUnknown && l != kUnknown) {
      const double t0 = 0.5 * (mx[j - 1] + mn[j - 1]), t1 = 0.5 * (mx[j] + mn[j]);
      const double T = 0.5 * (t0 + t1);
      const double a = I[j - 1], b = I[j];
      const double f = std::abs(b - a) > 1e-9 ? std::clamp((T - a) / (b - a), 0.0, 1.0) : 0.5;
      edge = (j - 1) + f;
    }
    cur.j1 = j - 1;
    cur.bottom = edge;
    runs->push_back(cur);
    cur = Run{l, j, j, edge, kNaN};
    prev = l;
  }
  cur.j1 = H - 1;
  runs->push_back(cur);
}

std::optional<HelixTracker::ColumnFit> HelixTracker::signatureAt(const std::vector<Run>& runs,
                                                                 int i, int u,
                                                                 std::vector<double>& v) const {
  const int n_stripes = static_cast<int>(p_.target.stripes.size());
  const int n_edges = static_cast<int>(edge_z_.size());
  if (runs[i].label != kDark) return std::nullopt;
  bool ok = true;
  int e = 0;
  for (int q = 0; q < n_stripes && ok; ++q) {
    const Run& d = runs[i + 2 * q];
    if (d.label != kDark) {
      ok = false;
      break;
    }
    if (q > 0 && runs[i + 2 * q - 1].label != kLight) ok = false;
    v[e++] = d.top;
    if (q + 1 < n_stripes) v[e++] = d.bottom;
  }
  if (!ok) return std::nullopt;
  double vm = 0;
  for (int q = 0; q < n_edges && ok; ++q) {
    if (std::isnan(v[q])) ok = false;
    vm += v[q];
  }
  if (!ok) return std::nullopt;
  vm /= n_edges;
  double szv = 0;
  for (int q = 0; q < n_edges; ++q) szv += (edge_z_[q] - edge_mean_) * (v[q] - vm);
  const double s = -szv / edge_szz_;
  if (!(s * thinnest_stripe_ >= p_.min_stripe_px)) return std::nullopt;
  const double p = vm + s * edge_mean_;
  double ss = 0, worst = 0;
  for (int q = 0; q < n_edges; ++q) {
    const double r = v[q] - (p - s * edge_z_[q]);
    ss += r * r;
    worst = std::max(worst, std::abs(r));
  }
  if (worst > p_.max_edge_residual) return std::nullopt;
  // The bottom stripe may merge with what is below it, but must not be thinner (within a
  // pixel's quantisation).
  const Run& last = runs[i + 2 * (n_stripes - 1)];
  if (!std::isnan(last.bottom) && last.bottom - last.top < 0.6 * thinnest_stripe_ * s - 0.6) {
    return std::nullopt;
  }
  ColumnFit f;
  f.u = u;
  f.p = p;
  f.s = s;
  f.vmean = vm;
  f.rms = std::sqrt(ss / n_edges);
  return f;
}

std::vector<HelixTracker::ColumnFit> HelixTracker::columnFits(const Planes& pl, int j_begin) const {
  const int W = pl.img.rows;
  const int n_stripes = static_cast<int>(p_.target.stripes.size());
  std::vector<ColumnFit> fits;
  std::vector<Run> runs;
  std::vector<double> v(edge_z_.size());
  for (int u = 0; u < W; ++u) {
    columnRuns(pl, u, j_begin, &runs);
    const int nr = static_cast<int>(runs.size());
    // Runs alternate dark / light between the first and last stripe: dark at i, i+2, ...
    for (int i = 0; i + 2 * (n_stripes - 1) < nr; ++i) {
      if (const auto f = signatureAt(runs, i, u, v)) fits.push_back(*f);
    }
  }
  return fits;
}

std::vector<HelixTracker::Pattern> HelixTracker::chainColumns(
    const std::vector<ColumnFit>& fits) const {
  std::vector<Pattern> pats;
  for (const ColumnFit& f : fits) {
    Pattern* best = nullptr;
    for (auto& pt : pats) {
      const ColumnFit& l = pt.fits.back();
      if (f.u - l.u < 1 || f.u - l.u > 2) continue;
      if (std::abs(f.vmean - l.vmean) > p_.max_row_jump) continue;
      if (std::abs(f.s - l.s) > p_.max_scale_jump * l.s) continue;
      best = &pt;
      break;
    }
    if (best) {
      best->fits.push_back(f);
    } else {
      pats.push_back(Pattern{});
      pats.back().fits.push_back(f);
    }
  }
  return pats;
}

void HelixTracker::measurePattern(const CameraIntrinsics& k, Pattern* pt) const {
  HelixPatternMeasurement& m = pt->m;
  m.columns = static_cast<int>(pt->fits.size());
  m.u_left = pt->fits.front().u - 0.5;
  m.u_right = pt->fits.back().u + 0.5;
  m.width_px = static_cast<int>(std::lround(m.u_right - m.u_left));
  const double psi_l = std::atan2(k.cx - m.u_left, k.fx);
  const double psi_r = std::atan2(k.cx - m.u_right, k.fx);
  m.bearing = 0.5 * (psi_l + psi_r);
  const double uc = 0.5 * (m.u_left + m.u_right);
  const double half = 0.5 * p_.central_fraction * (m.u_right - m.u_left);
  double row = 0, span = 0, rms = 0, su = 0, suu = 0, suv = 0, sv = 0;
  int n = 0;
  for (const auto& f : pt->fits) {
    rms += f.rms * f.rms;
    su += f.u - uc;
    suu += (f.u - uc) * (f.u - uc);
    sv += f.vmean;
    suv += (f.u - uc) * f.vmean;
    if (std::abs(f.u - uc) > std::max(half, 0.6)) continue;
    const double c = std::cos(std::atan2(k.cx - f.u, k.fx));
    row += (f.vmean - k.cy) * c;
    span += f.s * edgeSpan() * c;
    ++n;
  }
  m.fit_rms = std::sqrt(rms / pt->fits.size());
  const double nf = static_cast<double>(pt->fits.size());
  const double var_u = suu - su * su / nf;
  m.row_slope = var_u > 0 ? (suv - su * sv / nf) / var_u : 0.0;
  if (n > 0) {
    m.row_px = row / n;
    m.span_px = span / n;
    pt->scale = m.span_px / edgeSpan();
  }
}

std::vector<HelixTracker::Pattern> HelixTracker::findPatterns(const Planes& pl,
                                                              const CameraIntrinsics& k,
                                                              int j_begin) const {
  std::vector<Pattern> pats = chainColumns(columnFits(pl, j_begin));
  for (auto& pt : pats) measurePattern(k, &pt);
  return pats;
}

std::optional<double> HelixTracker::helixAzimuth(const Planes& pl, const Pattern& pat,
                                                 const CameraIntrinsics& k, double rho,
                                                 double rel_scale_sigma, double pitch, int* used,
                                                 std::string* reason) const {
  const common::HelixTarget& tg = p_.target;
  const double h = cal_->camera_height;
  // The cylinder seen from the camera, which may sit ahead of the pan axis (a 2 cm error in the
  // depth at 1 m is a 2 % error of the band's height above the stripes: 8 deg of heading).
  const double rho_cam = rho - cal_->camera_forward;
  double top_stripe = 0;
  for (const auto& st : tg.stripes) top_stripe = std::max(top_stripe, st[1]);
  const double z_lo = top_stripe + 0.25 * (tg.helix_bottom - 0.5 * tg.helix_band - top_stripe);
  const double z_hi = tg.top - 0.002;
  const double uc = 0.5 * (pat.m.u_left + pat.m.u_right);
  const double half = 0.5 * p_.central_fraction * (pat.m.u_right - pat.m.u_left);
  std::vector<Run> runs;
  std::vector<double> az;
  int found_any = 0;
  // The image's roll: the stripes' rows slope by it, beyond the slope a level camera sees on a
  // pattern off its axis (-(h - z̄) sin ψ / ρ', i.e. -row sin ψ / fy).
  const double roll = pat.m.row_slope + pat.m.row_px / k.fy * std::sin(pat.m.bearing);
  for (const auto& f : pat.fits) {
    if (std::abs(f.u - uc) > std::max(half, 0.6)) continue;
    const double psi = std::atan2(k.cx - f.u, k.fx);
    double range = 0;
    const auto beta = azimuthOffset(rho_cam, tg.radius, psi - pat.m.bearing, &range);
    if (!beta || std::abs(*beta) > p_.max_azimuth_offset) continue;
    const double scale = k.fy / (range * std::cos(psi));  // px per m at this column's depth
    // Rows of heights in this column, from its own stripes: a tilt moves both alike.
    const double p0 = f.vmean + edge_mean_ * scale;
    const double row_lo = p0 - z_hi * scale, row_hi = p0 - z_lo * scale;
    const double band = tg.helix_band * scale;
    columnRuns(pl, f.u, 0, &runs);
    int count = 0;
    double centre = 0;
    for (const Run& r : runs) {
      if (r.label != kDark || std::isnan(r.top) || std::isnan(r.bottom)) continue;
      if (r.top < row_lo || r.bottom > row_hi) continue;
      const double th = r.bottom - r.top;
      if (std::abs(th - band) > p_.helix_band_tolerance * band + 1.0) continue;
      ++count;
      centre = 0.5 * (r.top + r.bottom);
    }
    if (count != 1) continue;
    ++found_any;
    // Undo this image's pitch on the angles of band and stripes: a tilt moves rows by the same
    // angle, not by the same number of pixels.
    auto unpitch = [&](double v) {
      return k.cy + k.fy * std::tan(std::atan((v - k.cy) / k.fy) - pitch);
    };
    const double z_rel = edge_mean_ + (unpitch(f.vmean) - unpitch(centre)) / scale;
    // From the horizon instead (camera height h): exact for a level camera, off by range · tilt
    // otherwise. Each is off by its lever arm times the scale's relative error too.
    const double z_abs = h - (centre - k.cy) / scale;
    const double var_rel = std::pow((z_rel - edge_mean_) * rel_scale_sigma, 2) + 1e-12;
    const double var_abs = std::pow((h - z_abs) * rel_scale_sigma, 2) +
                           std::pow(range * std::tan(cal_->tilt_sigma), 2) + 1e-12;
    const double z = (z_rel * var_abs + z_abs * var_rel) / (var_rel + var_abs);
    const double a = std::clamp(tg.azimuthAtHeight(z), 0.0, 2 * kPi);
    // In a rolled image the band above is displaced sideways from the stripes below it: the
    // band's point lies on the cylinder's vertical line through column u + γ Δv.
    const double u_line = f.u + roll * (centre - f.vmean);
    const auto beta_line =
        azimuthOffset(rho_cam, tg.radius, std::atan2(k.cx - u_line, k.fx) - pat.m.bearing, nullptr);
    if (!beta_line) continue;
    az.push_back(a - *beta_line);
  }
  *used = 0;
  if (static_cast<int>(az.size()) < p_.min_helix_columns) {
    *reason = "no_helix";
    return std::nullopt;
  }
  auto circMean = [](const std::vector<double>& a, const std::vector<bool>* keep) {
    double c = 0, s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (keep && !(*keep)[i]) continue;
      c += std::cos(a[i]);
      s += std::sin(a[i]);
    }
    return std::atan2(s, c);
  };
  double mean = circMean(az, nullptr);
  // Drop columns far from the mean (a band misread), then average again.
  std::vector<bool> keep(az.size());
  int n = 0;
  for (int iter = 0; iter < 2; ++iter) {
    n = 0;
    for (std::size_t i = 0; i < az.size(); ++i) {
      keep[i] = std::abs(common::angleDiff(az[i], mean)) <= p_.max_helix_spread;
      n += keep[i] ? 1 : 0;
    }
    if (n == 0) break;
    mean = circMean(az, &keep);
  }
  if (n < p_.min_helix_columns || n < 0.6 * static_cast<double>(az.size())) {
    *reason = "helix_inconsistent";
    return std::nullopt;
  }
  *used = n;
  (void)found_any;
  return mean;
}

std::optional<HelixPatternMeasurement> HelixTracker::measurePattern(const cv::Mat& gray,
                                                                    const CameraIntrinsics& k,
                                                                    std::string* reason) const {
  auto fail = [reason](const char* why) -> std::optional<HelixPatternMeasurement> {
    if (reason) *reason = why;
    return std::nullopt;
  };
  if (gray.empty() || gray.type() != CV_8UC1) return fail("bad_image");
  const Planes pl = prepare(gray);
  const auto pats = findPatterns(pl, k, 0);
  const Pattern* best = nullptr;
  std::string why = "no_pattern";
  for (const auto& pt : pats) {
    std::string r;
    if (pt.m.columns < p_.min_columns) {
      r = "too_few_columns";
    } else {
      const double ratio = pt.m.width_px / (2 * p_.target.radius * pt.scale);
      if (ratio < p_.min_width_ratio || ratio > p_.max_width_ratio ||
          pt.m.columns < 0.7 * pt.m.width_px) {
        r = "width";
      }
    }
    if (r.empty()) {
      if (!best || pt.m.columns > best->m.columns) best = &pt;
    } else if (stageOf(r) > stageOf(why)) {
      why = r;
    }
  }
  if (!best) return fail(why.c_str());
  if (reason) reason->clear();
  return best->m;
}

std::optional<HelixTracker::Range> HelixTracker::fusedDistance(const Pattern& pt,
                                                               const CameraIntrinsics& k) const {
  const HelixCalibration& cal = *cal_;
  double slope_span = 0, slope_row = 0;
  const auto by_span = cal.distanceFromSpan(pt.m.span_px, &slope_span);
  if (!by_span) return std::nullopt;
  // The row a level camera sees at that distance, and how the distance goes with the row there
  // (linearised at the span's distance: the row itself may be far off with a tilt).
  const double row_level = cal.at(*by_span).row_px;
  if (!cal.distanceFromRow(row_level, &slope_row)) slope_row = -*by_span / row_level;
  // Pixel noise of the central columns' edges: quantisation of each edge, independent.
  int central = 0;
  const double uc = 0.5 * (pt.m.u_left + pt.m.u_right);
  for (const auto& f : pt.fits) {
    if (std::abs(f.u - uc) <= std::max(0.5 * p_.central_fraction * pt.m.width_px, 0.6)) ++central;
  }
  const double n = std::max(central, 1);
  const double q2 = kQuantSigma * kQuantSigma;
  const double var_span_px = q2 * edgeSpan() * edgeSpan() / (edge_szz_ * n);
  const double tilt_px = k.fy * std::tan(cal.tilt_sigma);
  const double var_row_px = q2 / (edge_z_.size() * n) + tilt_px * tilt_px;
  // The row against the level camera's row for the span: within noise and tilt, and the
  // table's own relative tolerance.
  const double d_row = pt.m.row_px - row_level;
  const double row_per_span = row_level / pt.m.span_px;
  const double sigma_d = std::sqrt(var_row_px + row_per_span * row_per_span * var_span_px);
  Range r;
  r.consistent = std::abs(d_row) <= 3 * sigma_d + p_.max_span_disagreement * row_level + 1.0;
  const double var_s = slope_span * slope_span * var_span_px;
  const double var_r = slope_row * slope_row * var_row_px;
  r.rho = *by_span + var_s / (var_s + var_r) * slope_row * d_row;
  r.pitch = std::atan(d_row / k.fy);
  r.sigma = std::sqrt(var_s * var_r / (var_s + var_r));
  return r;
}

TrackerResult HelixTracker::detect(const cv::Mat& gray, const CameraIntrinsics& k,
                                   double pan) const {
  TrackerResult res;
  if (gray.empty() || gray.type() != CV_8UC1) {
    res.reason = "bad_image";
    return res;
  }
  if (!cal_) {
    res.reason = "not_calibrated";
    return res;
  }
  const HelixCalibration& cal = *cal_;
  auto near = [](double a, double b, double tol) { return std::abs(a - b) <= tol; };
  if (gray.cols != cal.width || gray.rows != cal.height ||
      !near(k.fx, cal.intrinsics.fx, 1e-3 * cal.intrinsics.fx) ||
      !near(k.fy, cal.intrinsics.fy, 1e-3 * cal.intrinsics.fy) ||
      !near(k.cx, cal.intrinsics.cx, 0.5) || !near(k.cy, cal.intrinsics.cy, 0.5)) {
    res.reason = "camera_mismatch";
    return res;
  }
  const Planes pl = prepare(levelling_(gray));
  // A level camera above the stripes sees them below the horizon row only, a tilted one up to
  // max_tilt above it.
  double top_stripe = 0;
  for (const auto& st : p_.target.stripes) top_stripe = std::max(top_stripe, st[1]);
  const int j_begin = cal.camera_height > top_stripe
                          ? static_cast<int>(std::floor(k.cy - k.fy * std::tan(p_.max_tilt))) - 1
                          : 0;
  const auto pats = findPatterns(pl, k, j_begin);
  res.hypotheses = static_cast<int>(pats.size());
  std::string why = "no_pattern";
  std::vector<TrackerDetection> accepted;
  std::vector<double> accepted_bearing;
  for (const auto& pt : pats) {
    const HelixPatternMeasurement& m = pt.m;
    auto reject = [&why](const char* r) {
      if (stageOf(r) > stageOf(why)) why = r;
    };
    if (m.columns < p_.min_columns) {
      reject("too_few_columns");
      continue;
    }
    const double ratio = m.width_px / (2 * p_.target.radius * pt.scale);
    if (ratio < p_.min_width_ratio || ratio > p_.max_width_ratio || m.columns < 0.7 * m.width_px) {
      reject("width");
      continue;
    }
    const auto range = fusedDistance(pt, k);
    if (!range) {
      reject("out_of_range");
      continue;
    }
    if (!range->consistent) {
      reject("span_mismatch");
      continue;
    }
    const auto rho = std::optional<double>(range->rho);
    int used = 0;
    std::string hr;
    const auto a_f = helixAzimuth(pl, pt, k, *rho, range->sigma / *rho, range->pitch, &used, &hr);
    if (!a_f) {
      reject(hr.c_str());
      continue;
    }
    TrackerDetection d;
    const double phi = common::wrapAngle(pan + m.bearing);
    d.triplet = {*rho, phi, common::wrapAngle(phi + kPi - *a_f)};
    // Covariance: calibration residuals, floored by quantisation noise propagated.
    const HelixCalibrationEntry e = cal.at(*rho);
    int central = 0;
    const double uc = 0.5 * (m.u_left + m.u_right);
    for (const auto& f : pt.fits) {
      if (std::abs(f.u - uc) <= std::max(0.5 * p_.central_fraction * m.width_px, 0.6)) ++central;
    }
    const double s_rho = std::max(e.sigma_rho, range->sigma);
    central = std::max(central, 1);
    const double s_phi = std::max(e.sigma_phi, kQuantSigma / k.fx);
    const double turn = 2 * kPi / (p_.target.helix_top - p_.target.helix_bottom);  // rad / m
    const double s_helix = turn * kQuantSigma / (pt.scale * std::sqrt(2.0 * used));
    const double s_theta = std::max(e.sigma_theta, std::hypot(s_phi, s_helix));
    d.cov.setZero();
    d.cov(0, 0) = s_rho * s_rho;
    d.cov(1, 1) = s_phi * s_phi;
    d.cov(2, 2) = s_theta * s_theta;
    d.cov(1, 2) = d.cov(2, 1) = s_phi * s_phi;  // θ = φ + π − a_f
    setTargetFromTriplet(&d);
    d.quality = std::clamp(static_cast<double>(m.columns) / std::max(1, m.width_px), 0.0, 1.0) *
                std::clamp(static_cast<double>(used) / central, 0.0, 1.0);
    d.residual_rms = 0.0;
    accepted.push_back(d);
    accepted_bearing.push_back(phi);
  }
  if (accepted.empty()) {
    res.reason = why;
    return res;
  }
  for (std::size_t i = 1; i < accepted.size(); ++i) {
    if ((accepted[i].target.translation() - accepted[0].target.translation()).norm() >
        2 * p_.target.radius) {
      res.reason = "ambiguous";
      return res;
    }
  }
  res.detection = accepted.front();
  return res;
}

}  // namespace tether::tracker
