#include "tracker/laser_target_tracker.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace tether::tracker {

using common::kPi;
using common::Pose2;
using common::wrapAngle;

namespace {

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Beams whose predicted hit is this close to a fin end, or this oblique, are too sensitive to
// the pose to count as contradicting it (they may still support it).
constexpr double kEndMargin = 0.02;       // m
constexpr double kClearIncidence = 0.17;  // |cos| ≈ sin(10°)
constexpr double kFitIncidence = 0.15;    // beams more oblique than this are left out of the fit
constexpr int kWellSeenFin = 15;          // beams on the second-best fin that rule out relabelling

}  // namespace

LaserTrackerParams LaserTrackerParams::forScanner(const std::string& name) {
  LaserTrackerParams p;
  if (name == "exact") return p;
  if (name == "accurange4000") {
    p.scan_period = 0.1;
    p.incidence_exponent = 0.5;
    p.resolution = 0.01;
    p.angular_jitter = 0.00044;  // one count of a 4096-count encoder
    p.min_points = 16;
    return p;
  }
  throw std::invalid_argument("laser scanner '" + name + "': expected 'exact' or 'accurange4000'");
}

double LaserTrackerParams::beamSigma(double range, double incidence_cos) const {
  const double c = std::max(incidence_cos, 0.05);
  const double s = incidence_exponent > 0 ? sigma / std::pow(c, incidence_exponent) : sigma;
  if (resolution <= 0 && angular_jitter <= 0) return s;
  const double along = range * std::sqrt(1.0 - c * c) / c * angular_jitter;
  return std::sqrt(s * s + resolution * resolution / 12.0 + along * along);
}

void LaserTrackerParams::read(common::ParamReader& r) {
  r.read("sigma", sigma, 1e-5, 1.0);
  r.read("incidence_exponent", incidence_exponent, 0.0, 4.0);
  r.read("resolution", resolution, 0.0, 1.0);
  double jitter_mrad = 1000.0 * angular_jitter;
  r.read("angular_jitter_mrad", jitter_mrad, 0.0, 100.0);
  angular_jitter = 1e-3 * jitter_mrad;
  r.read("min_segment_length", min_segment_length, 0.0, 1.0);
  r.read("length_tolerance", length_tolerance, 0.0, 1.0);
  r.read("centre_tolerance", centre_tolerance, 0.0, 1.0);
  double angle_tol_deg = common::rad2deg(angle_tolerance);
  r.read("angle_tolerance_deg", angle_tol_deg, 0.1, 30.0);
  angle_tolerance = common::deg2rad(angle_tol_deg);
  r.read("min_target_range", min_target_range, 0.0, 100.0);
  r.read("min_points", min_points, 3, 10000);
  r.read("min_fin_points", min_fin_points, 2, 10000);
  r.read("max_rms_sigma", max_rms_sigma, 0.1, 100.0);
  r.read("support_sigma", support_sigma, 0.1, 100.0);
  r.read("support_min", support_min, 0.0, 1.0);
  r.read("max_violation_fraction", max_violation_fraction, 0.0, 1.0);
  r.read("continuation_distance", continuation_distance, 0.0, 1.0);
  r.read("foreground_gap", foreground_gap, 0.0, 100.0);
  r.read("max_hidden_fraction", max_hidden_fraction, 0.0, 1.0);
  r.read("ambiguity_distance", ambiguity_distance, 0.0, 10.0);
  r.read("ambiguity_cost", ambiguity_cost, 0.0, 1e6);
  r.read("min_acquisition_quality", min_acquisition_quality, 0.0, 1.0);
  r.read("fit_iterations", fit_iterations, 1, 100);
  r.read("max_hypotheses", max_hypotheses, 1, 100000);
  r.read("scan_period", scan_period, 0.0, 10.0);
  common::ParamReader& s = r.child("segmenter");
  s.read("jump_min", segmenter.jump_min, 0.0, 10.0);
  s.read("jump_beams", segmenter.jump_beams, 0.0, 1000.0);
  s.read("split_threshold", segmenter.split_threshold, 1e-4, 1.0);
  s.read("min_points", segmenter.min_points, 2, 1000);
  s.read("sac_threshold", segmenter.sac_threshold, 1e-4, 1.0);
  s.read("sac_iterations", segmenter.sac_iterations, 1, 10000);
  s.read("max_fit_length", segmenter.max_fit_length, 0.0, 100.0);
}

LaserTargetTracker::LaserTargetTracker(const LaserTrackerParams& p)
    : p_(p), model_(p.target), segmenter_(p.segmenter) {}

std::vector<int> LaserTargetTracker::windowBeams(const LaserScan& scan, double centre_angle,
                                                 double half_width) const {
  std::vector<int> out;
  const int n = scan.size();
  if (n == 0) return out;
  if (half_width >= kPi) {
    out.resize(n);
    for (int i = 0; i < n; ++i) out[i] = i;
    return out;
  }
  // The window may straddle the ±π seam of the scan's angles: the copy shifted by +2π holds
  // its lowest angles, then the unshifted one, then the one shifted by −2π.
  for (double k : {2 * kPi, 0.0, -2 * kPi}) {
    const int lo = scan.lowerBound(centre_angle - half_width + k);
    const int hi = scan.lowerBound(centre_angle + half_width + k);
    for (int i = lo; i < hi; ++i) out.push_back(i);
  }
  return out;
}

std::vector<Pose2> LaserTargetTracker::hypotheses(
    const std::vector<ScanSegment>& segments,
    const std::optional<LaserPrediction>& prediction) const {
  const double L = p_.target.fin_length;
  std::vector<const ScanSegment*> fins;
  for (const auto& s : segments) {
    if (!s.fitted || s.length() < p_.min_segment_length || s.length() > L + p_.length_tolerance) {
      continue;
    }
    if (prediction && (s.centroid - prediction->position).norm() > prediction->gate_radius + L) {
      continue;
    }
    fins.push_back(&s);
  }
  std::vector<Pose2> out;
  const double min_sin = std::sin(common::deg2rad(25.0));
  for (size_t i = 0; i < fins.size(); ++i) {
    for (size_t j = i + 1; j < fins.size(); ++j) {
      const ScanSegment& a = *fins[i];
      const ScanSegment& b = *fins[j];
      if ((a.centroid - b.centroid).norm() > 2 * L + 0.1) continue;
      const double s = cross(a.direction, b.direction);
      if (std::abs(s) < min_sin) continue;
      // Intersection of the two lines: a.c + ta a.d = b.c + tb b.d.
      const double ta = cross(b.centroid - a.centroid, b.direction) / s;
      const Eigen::Vector2d P = a.centroid + ta * a.direction;
      if (P.norm() < p_.min_target_range) continue;
      if (prediction && (P - prediction->position).norm() > prediction->gate_radius) continue;
      // Each segment must run outwards from P, starting near it and ending within a fin length.
      auto outward = [&](const ScanSegment& g, Eigen::Vector2d* u) {
        Eigen::Vector2d d = g.direction;
        const Eigen::Vector2d mid = 0.5 * (g.endFirst() + g.endLast());
        if ((mid - P).dot(d) < 0) d = -d;
        const double t1 = (g.endFirst() - P).dot(d), t2 = (g.endLast() - P).dot(d);
        *u = d;
        return std::min(t1, t2) >= -p_.centre_tolerance &&
               std::max(t1, t2) <= L + p_.length_tolerance;
      };
      Eigen::Vector2d ua, ub;
      if (!outward(a, &ua) || !outward(b, &ub)) continue;
      double ang = std::atan2(cross(ua, ub), ua.dot(ub));
      if (ang < 0) ang += 2 * kPi;
      for (int k = 0; k < 3; ++k) {
        const double g = p_.target.gapAfter(k);
        const Eigen::Vector2d* uk = nullptr;
        const Eigen::Vector2d* uk1 = nullptr;
        if (std::abs(ang - g) < p_.angle_tolerance) {
          uk = &ua;
          uk1 = &ub;
        } else if (std::abs(2 * kPi - ang - g) < p_.angle_tolerance) {
          uk = &ub;
          uk1 = &ua;
        } else {
          continue;
        }
        const double h1 = std::atan2(uk->y(), uk->x()) - p_.target.fin_angles[k];
        const double h2 = std::atan2(uk1->y(), uk1->x()) - p_.target.fin_angles[(k + 1) % 3];
        const double heading = std::atan2(std::sin(h1) + std::sin(h2), std::cos(h1) + std::cos(h2));
        const Pose2 h(P.x(), P.y(), heading);
        bool dup = false;
        for (const auto& o : out) {
          if ((o.translation() - h.translation()).norm() < 0.03 &&
              std::abs(common::angleDiff(o.theta, h.theta)) < common::deg2rad(5.0)) {
            dup = true;
            break;
          }
        }
        if (!dup) out.push_back(h);
      }
    }
  }
  return out;
}

LaserFitCheck LaserTargetTracker::check(const LaserScan& scan, const Pose2& pose) const {
  LaserFitCheck c;
  c.pose = pose;
  const double rho = pose.translation().norm();
  const std::vector<int> win =
      windowBeams(scan, std::atan2(pose.y, pose.x), model_.angularRadius(rho, 0.03));
  // Support tolerance of a beam at normal incidence (points off the fins, the scan's reach).
  const double tol = std::max(p_.support_sigma * p_.beamSigma(rho, 1.0), p_.support_min);
  const double L = p_.target.fin_length;
  const PosedTarget pt = model_.posed(pose);
  std::array<int, 3> fin_support{0, 0, 0};
  double ss = 0.0, ss_sigma = 0.0;
  int first = -1, last = -1;  // positions in win of the first and last predicted hit
  for (size_t w = 0; w < win.size(); ++w) {
    const int i = win[w];
    const auto hit = model_.rayCast(pt, scan.direction(i));
    if (!hit) continue;
    if (first < 0) first = static_cast<int>(w);
    last = static_cast<int>(w);
    bool clear =
        hit->incidence_cos >= kClearIncidence && hit->s > kEndMargin && hit->s < L - kEndMargin;
    // Beyond the scanner's reach a fin gives no return; that is not evidence against it.
    const double beam_sigma = p_.beamSigma(hit->range, hit->incidence_cos);
    const double beam_tol = std::max(p_.support_sigma * beam_sigma, p_.support_min);
    if (hit->range > scan.range_max - beam_tol) clear = false;
    if (clear) ++c.predicted;
    if (scan.valid(i)) {
      const double e = scan.ranges[i] - hit->range;
      if (std::abs(e) <= beam_tol) {
        ++c.support;
        ++fin_support[hit->fin];
        ss += e * e;
        ss_sigma += (e / beam_sigma) * (e / beam_sigma);
        c.support_beams.push_back(i);
        continue;
      }
      // Something well in front (a pillar between base and explorer) hides part of the
      // target: no evidence against it. Anything nearer the fins violates their free space.
      if (clear && e < -p_.foreground_gap) {
        ++c.hidden;
      } else if (clear) {
        (e < 0 ? c.occluded : c.missing)++;
      }
    } else if (clear) {
      ++c.missing;
    }
  }
  // Just past the target's angular extent nothing may lie against a fin: a real fin ends there.
  // Beams are examined outwards past each end of the target's angular extent, at least two
  // valid ones and then while they pass within the continuation distance of the edge (never
  // less than 2.5 beam spacings, for coarse scanners). Points on the fins themselves (a tip
  // a beam wider than predicted) are skipped. Where the scan's field of view ends first, the
  // target's surroundings are unknown: rejected too.
  if (first >= 0) {
    std::array<Eigen::Vector2d, 3> tips;
    for (int f = 0; f < 3; ++f) tips[f] = p_.target.finTip(pose, f);
    const int n = scan.size();
    const bool circle = scan.fullCircle();
    for (int side : {-1, 1}) {
      const int edge = win[side < 0 ? first : last];
      const int step_to = std::clamp(edge + side, 0, n - 1);
      const double spacing =
          std::abs(common::angleDiff(scan.angles[step_to], scan.angles[edge])) * (rho - L);
      const double reach = std::max(p_.continuation_distance, 2.5 * spacing);
      int examined = 0;
      for (int k = 1; k < n; ++k) {
        int i = edge + side * k;
        if (i < 0 || i >= n) {
          if (!circle) {
            if (examined < 2) c.at_scan_edge = true;
            break;
          }
          i = (i + n) % n;
        }
        const double lateral =
            std::abs(common::angleDiff(scan.angles[i], scan.angles[edge])) * std::max(rho - L, 0.0);
        if (examined >= 2 && lateral > reach) break;
        if (!scan.valid(i)) {
          ++examined;  // a beam passing by freely
          continue;
        }
        const Eigen::Vector2d q = scan.point(i);
        if (model_.distanceToFins(pt, q) <= tol) continue;
        ++examined;
        double near_tip = 1e300;
        for (const auto& t : tips) near_tip = std::min(near_tip, (q - t).norm());
        if (near_tip < reach) ++c.continuation;
      }
    }
  }
  std::sort(c.support_beams.begin(), c.support_beams.end());
  c.rms = c.support > 0 ? std::sqrt(ss / c.support) : 0.0;
  c.rms_sigma = c.support > 0 ? std::sqrt(ss_sigma / c.support) : 0.0;
  for (int f = 0; f < 3; ++f) c.fins_seen += fin_support[f] >= p_.min_fin_points ? 1 : 0;
  std::sort(fin_support.begin(), fin_support.end());
  c.second_fin_support = fin_support[1];
  const int allowed =
      std::max(1, static_cast<int>(std::floor(p_.max_violation_fraction * c.predicted)));
  if (c.support < p_.min_points) {
    c.reject = "too_few_points";
  } else if (c.fins_seen < 2) {
    c.reject = "one_fin";
  } else if (c.rms_sigma > p_.max_rms_sigma) {
    c.reject = "residual";
  } else if (c.occluded > allowed) {
    c.reject = "free_space";
  } else if (c.missing > allowed) {
    c.reject = "missing_returns";
  } else if (c.hidden > p_.max_hidden_fraction * c.predicted) {
    c.reject = "hidden";
  } else if (c.continuation > 0) {
    c.reject = "continuation";
  } else if (c.at_scan_edge) {
    c.reject = "scan_edge";
  }
  return c;
}

LaserFitCheck LaserTargetTracker::fitAndCheck(const LaserScan& input, const Pose2& initial) const {
  LaserScan local;
  if (!input.prepared()) {
    local = input;
    local.prepare();
  }
  const LaserScan& scan = input.prepared() ? input : local;
  Pose2 pose = initial;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  int used = 0;
  double ss = 0.0;
  for (int it = 0; it < p_.fit_iterations; ++it) {
    const double rho = pose.translation().norm();
    if (rho < 1e-3) break;
    const std::vector<int> win =
        windowBeams(scan, std::atan2(pose.y, pose.x), model_.angularRadius(rho, 0.03));
    H.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    used = 0;
    ss = 0.0;
    const PosedTarget pt = model_.posed(pose);
    for (int i : win) {
      if (!scan.valid(i)) continue;
      const auto hit = model_.rayCast(pt, scan.direction(i));
      if (!hit || hit->incidence_cos < kFitIncidence) continue;
      const double e = scan.ranges[i] - hit->range;
      // Association gate shrinks from a few centimetres (hypothesis error) to the noise level.
      const double beam_sigma = p_.beamSigma(hit->range, hit->incidence_cos);
      const double final_gate = std::max(p_.support_sigma * beam_sigma, p_.support_min);
      const double gate = it == 0   ? std::max(0.06, final_gate)
                          : it == 1 ? std::max(0.03, final_gate)
                                    : final_gate;
      if (std::abs(e) > gate) continue;
      // Weighted by the beam's expected noise.
      const double w = 1.0 / (beam_sigma * beam_sigma);
      const Eigen::RowVector3d J = model_.rangeJacobian(pt, scan.direction(i), hit->fin);
      H += w * J.transpose() * J;
      g += w * J.transpose() * e;
      ss += w * e * e;
      ++used;
    }
    if (used < 4) break;
    // Small damping keeps a nearly degenerate first step (one fin well seen) bounded.
    Eigen::Matrix3d Hd = H;
    Hd.diagonal() *= 1.0 + 1e-6;
    const Eigen::Vector3d delta = Hd.ldlt().solve(g);
    if (!delta.allFinite()) break;
    pose = Pose2(pose.x + delta.x(), pose.y + delta.y(), pose.theta + delta.z());
    if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-5 && it >= 2) break;
  }
  LaserFitCheck c = check(scan, pose);
  // Covariance of the least-squares fit at the solution (range residuals, sigma floored at the
  // scanner's).
  H.setZero();
  ss = 0.0;
  used = 0;
  const PosedTarget pt = model_.posed(pose);
  for (int i : c.support_beams) {
    const auto hit = model_.rayCast(pt, scan.direction(i));
    if (!hit || hit->incidence_cos < kFitIncidence) continue;
    const double beam_sigma = p_.beamSigma(hit->range, hit->incidence_cos);
    const double w = 1.0 / (beam_sigma * beam_sigma);
    const Eigen::RowVector3d J = model_.rangeJacobian(pt, scan.direction(i), hit->fin);
    H += w * J.transpose() * J;
    const double e = scan.ranges[i] - hit->range;
    ss += w * e * e;
    ++used;
  }
  // Weighted least squares: the covariance is H⁻¹, scaled up when the residuals exceed the
  // expected noise (never down).
  const double scale = std::max(1.0, used > 3 ? ss / (used - 3) : 0.0);
  Eigen::FullPivLU<Eigen::Matrix3d> lu(H);
  if (used >= 4 && lu.isInvertible()) {
    c.cov = scale * lu.inverse();
  } else if (c.reject.empty()) {
    c.reject = "too_few_points";
  }
  return c;
}

double LaserTargetTracker::robustCost(const LaserScan& scan, const Pose2& pose,
                                      const Pose2& window_pose) const {
  const double rho = window_pose.translation().norm();
  const std::vector<int> win =
      windowBeams(scan, std::atan2(window_pose.y, window_pose.x), model_.angularRadius(rho, 0.05));
  const double cap2 = 25.0;  // a beam the pose cannot explain costs as much as a 5-sigma one
  const double L = p_.target.fin_length;
  double cost = 0.0;
  const PosedTarget pt = model_.posed(pose);
  for (int i : win) {
    const auto hit = model_.rayCast(pt, scan.direction(i));
    if (hit) {
      if (hit->range > scan.range_max) continue;
      if (!scan.valid(i)) {
        cost += cap2;
        continue;
      }
      const double e = (scan.ranges[i] - hit->range) / p_.beamSigma(hit->range, hit->incidence_cos);
      cost += std::min(e * e, cap2);
    } else if (scan.valid(i) && (scan.point(i) - pose.translation()).norm() < L) {
      cost += cap2;  // a point among the fins that no fin explains
    }
  }
  return cost;
}

std::vector<int> LaserTargetTracker::beamOrder(
    const LaserScan& scan, const std::optional<LaserPrediction>& prediction) const {
  std::vector<int> order;
  if (prediction) {
    const Eigen::Vector2d q = prediction->position;
    const double reach = prediction->gate_radius + p_.target.fin_length + 0.05;
    const double rho = q.norm();
    const double half = rho > reach ? std::asin(reach / rho) : kPi;
    return windowBeams(scan, std::atan2(q.y(), q.x()), half);
  }
  const int n = scan.size();
  order.reserve(n);
  int start = 0;
  if (scan.fullCircle()) {
    // Start at a missing return or a range jump so no cluster is cut at the seam.
    double best = -1.0;
    for (int i = 0; i < n; ++i) {
      const int j = (i + n - 1) % n;
      if (!scan.valid(i) || !scan.valid(j)) {
        start = i;
        break;
      }
      const double d = std::abs(scan.ranges[i] - scan.ranges[j]);
      if (d > best) {
        best = d;
        start = i;
      }
    }
  }
  for (int k = 0; k < n; ++k) order.push_back((start + k) % n);
  return order;
}

std::vector<LaserFitCheck> LaserTargetTracker::acceptedFits(
    const LaserScan& scan, const std::vector<Pose2>& hyps,
    const std::optional<LaserPrediction>& prediction, std::string* reason) const {
  std::vector<LaserFitCheck> accepted;
  std::vector<LaserFitCheck> rejected;
  rejected.reserve(hyps.size());
  auto consider = [&](const Pose2& h) {
    LaserFitCheck c = fitAndCheck(scan, h);
    if (prediction &&
        (c.pose.translation() - prediction->position).norm() > prediction->gate_radius) {
      c.reject = "out_of_gate";
    }
    if (!c.reject.empty()) {
      rejected.push_back(std::move(c));
      return;
    }
    for (auto& a : accepted) {
      if ((a.pose.translation() - c.pose.translation()).norm() < 0.02 &&
          std::abs(common::angleDiff(a.pose.theta, c.pose.theta)) < common::deg2rad(3.0)) {
        if (c.support > a.support || (c.support == a.support && c.rms < a.rms)) a = c;
        return;
      }
    }
    accepted.push_back(std::move(c));
  };
  for (const Pose2& h : hyps) consider(h);
  if (accepted.empty()) {
    const LaserFitCheck* best_rejected = nullptr;
    for (const auto& c : rejected) {
      if (!best_rejected || c.support > best_rejected->support) best_rejected = &c;
    }
    *reason = best_rejected ? best_rejected->reject : "no_fin_pair";
    return accepted;
  }
  // Far away, with a fin seen nearly edge-on, the same points can sometimes be fitted with the
  // fins relabelled (the target turned by about 120°). Try every relabelling of each accepted
  // fit, so a wrong labelling never stands unchallenged.
  // With two fins each well covered no relabelling fits, so this is skipped then.
  const size_t first_accepted = accepted.size();
  for (size_t k = 0; k < first_accepted; ++k) {
    if (accepted[k].second_fin_support >= kWellSeenFin) continue;
    const Pose2 base = accepted[k].pose;
    for (int from = 0; from < 3; ++from) {
      for (int to = 0; to < 3; ++to) {
        if (from == to) continue;
        const double turn = p_.target.fin_angles[to] - p_.target.fin_angles[from];
        consider(Pose2(base.x, base.y, base.theta + turn));
      }
    }
  }
  std::sort(accepted.begin(), accepted.end(), [](const LaserFitCheck& a, const LaserFitCheck& b) {
    return a.support != b.support ? a.support > b.support : a.rms < b.rms;
  });
  return accepted;
}

bool LaserTargetTracker::ambiguous(const LaserScan& scan,
                                   const std::vector<LaserFitCheck>& accepted) const {
  for (size_t k = 1; k < accepted.size(); ++k) {
    const bool far = (accepted[k].pose.translation() - accepted[0].pose.translation()).norm() >
                     p_.ambiguity_distance;
    const bool turned = std::abs(common::angleDiff(accepted[k].pose.theta,
                                                   accepted[0].pose.theta)) > common::deg2rad(10);
    if (far) return true;
    if (turned) {
      // Same place, different heading: keep the best only if the beams clearly prefer it.
      const double cost_best = robustCost(scan, accepted[0].pose, accepted[0].pose);
      const double cost_other = robustCost(scan, accepted[k].pose, accepted[0].pose);
      if (cost_other - cost_best < p_.ambiguity_cost) return true;
    }
  }
  return false;
}

TrackerDetection LaserTargetTracker::detectionFrom(const LaserFitCheck& b,
                                                   const LaserScan& scan) const {
  TrackerDetection d;
  d.target = b.pose;
  d.target_cov = b.cov;
  setTripletFromTarget(&d);
  d.residual_rms = b.rms;
  d.used_beams = b.support_beams;
  d.visible_fins = b.fins_seen;
  const double frac = b.predicted > 0 ? std::min(1.0, double(b.support) / b.predicted) : 1.0;
  const double excess = std::max(0.0, b.rms_sigma - 1.0);
  d.quality = frac * std::exp(-excess);
  if (p_.scan_period > 0 && scan.size() > 0) {
    double turned = std::atan2(b.pose.y, b.pose.x) - scan.angles[0];
    turned -= 2 * kPi * std::floor(turned / (2 * kPi));
    d.time_offset = p_.scan_period * turned / (2 * kPi);
  }
  return d;
}

TrackerResult LaserTargetTracker::detect(const LaserScan& input,
                                         const std::optional<LaserPrediction>& prediction) const {
  LaserScan local;
  if (!input.prepared()) {
    local = input;
    local.prepare();
  }
  const LaserScan& scan = input.prepared() ? input : local;
  TrackerResult res;
  const std::vector<int> order = beamOrder(scan, prediction);
  if (std::none_of(order.begin(), order.end(), [&](int i) { return scan.valid(i); })) {
    res.reason = "no_points";
    return res;
  }
  const std::vector<ScanSegment> segs = segmenter_.segments(scan, order);
  std::vector<Pose2> hyps = hypotheses(segs, prediction);
  res.hypotheses = static_cast<int>(hyps.size());
  if (hyps.empty()) {
    res.reason = "no_fin_pair";
    return res;
  }
  if (static_cast<int>(hyps.size()) > p_.max_hypotheses) hyps.resize(p_.max_hypotheses);
  const std::vector<LaserFitCheck> accepted = acceptedFits(scan, hyps, prediction, &res.reason);
  if (accepted.empty()) return res;
  if (ambiguous(scan, accepted)) {
    res.reason = "ambiguous";
    return res;
  }
  TrackerDetection d = detectionFrom(accepted[0], scan);
  if (!prediction && d.quality < p_.min_acquisition_quality) {
    res.reason = "low_quality";
    return res;
  }
  res.detection = std::move(d);
  return res;
}

}  // namespace tether::tracker
