#include "datasets/mrclam_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "common/angle.h"
#include "fusion/chi_square.h"
#include "fusion/consistency.h"
#include "fusion/multi_robot_ekf.h"
#include "fusion/pose_ekf.h"
#include "fusion/range_bearing.h"

namespace tether::datasets {

using common::Pose2;
using common::PoseWithCovariance;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

// A robot's dead-reckoned odometry poses (own frame) with interpolation at any time.
struct OdometryTrack {
  std::vector<TimedPose> poses;
  Pose2 at(int64_t t) const {
    if (poses.empty()) return Pose2();
    if (t <= poses.front().utime) return poses.front().pose;
    if (t >= poses.back().utime) return poses.back().pose;
    auto it = std::lower_bound(poses.begin(), poses.end(), t,
                               [](const TimedPose& p, int64_t u) { return p.utime < u; });
    if (it->utime == t) return it->pose;
    const auto& a = *std::prev(it);
    return fusion::interpolatePose(a.pose, it->pose,
                                   double(t - a.utime) / double(it->utime - a.utime));
  }
};

// Squared-error accumulator of one estimate against the truth.
struct Accumulator {
  double se_pos = 0.0, se_th = 0.0, nees_sum = 0.0;
  int64_t n = 0, n_within = 0;
  double nees95 = fusion::chiSquareQuantile(0.95, 3);
  void add(const Pose2& est, const Eigen::Matrix3d* cov, const Pose2& truth) {
    const Eigen::Vector3d e = common::poseError(est, truth);
    se_pos += e.head<2>().squaredNorm();
    se_th += e.z() * e.z();
    if (cov) {
      const double nees = fusion::poseNees(est, *cov, truth);
      nees_sum += nees;
      if (nees <= nees95) ++n_within;
    }
    ++n;
  }
  MethodErrors result(bool with_nees) const {
    MethodErrors m;
    m.samples = n;
    if (n == 0) return m;
    m.position_rmse_m = std::sqrt(se_pos / n);
    m.heading_rmse_rad = std::sqrt(se_th / n);
    if (with_nees) {
      m.mean_nees = nees_sum / n;
      m.nees_within_95 = double(n_within) / n;
    }
    return m;
  }
};

struct Setup {
  const MrclamDataset& ds;
  const MrclamEvalParams& params;
  MeasurementNoise noise;
  fusion::OdometryNoise odo_noise;
  std::vector<OdometryTrack> tracks;
  int64_t t_start = 0, t_end = 0;
  std::vector<int64_t> grid;

  std::optional<Pose2> truth(int robot, int64_t t) const {
    return interpolateTrack(ds.robots[robot].groundtruth, t);
  }
  Eigen::Matrix3d initialCov() const {
    const double a = params.initial_sigma_xy_m, b = params.initial_sigma_theta_rad;
    return Eigen::Vector3d(a * a, a * a, b * b).asDiagonal();
  }
  Eigen::Matrix3d knownCov() const {
    const double a = params.known_sigma_xy_m, b = params.known_sigma_theta_rad;
    return Eigen::Vector3d(a * a, a * a, b * b).asDiagonal();
  }
};

// Which observations a single-robot filter uses.
enum class Mode { kOdometry, kTether, kLandmark };

struct RunOutput {
  MethodErrors fused, odometry;
  std::vector<Pose2> fused_traj, odo_traj;  // at the grid times (for the plot)
};

// Robot `i` alone in a PoseEkf, fed its odometry poses and the chosen observations in time order.
RunOutput runSingle(const Setup& s, int i, Mode mode, int base, bool keep_traj) {
  const MrclamDataset& ds = s.ds;
  fusion::PoseEkfParams p;
  p.odometry = s.odo_noise;
  p.gate_probability = s.params.gate_probability;
  fusion::PoseEkf ekf(p);
  const auto start_truth = s.truth(i, s.t_start);
  if (!start_truth) {
    throw std::runtime_error(ds.robots[i].name + ": no ground truth at the start time");
  }
  ekf.initialize(s.t_start, *start_truth, s.initialCov(), s.tracks[i].at(s.t_start));

  // Observation events: (utime, observer, measurement).
  struct Obs {
    int64_t utime;
    int observer;
    const MrclamMeasurement* m;
  };
  std::vector<Obs> obs;
  if (mode == Mode::kLandmark) {
    for (const auto& m : ds.robots[i].measurements) {
      if (ds.landmarks.count(m.subject)) obs.push_back({m.utime, i, &m});
    }
  } else if (mode == Mode::kTether) {
    for (const auto& m : ds.robots[i].measurements) {
      if (m.subject == base + 1) obs.push_back({m.utime, i, &m});
    }
    for (const auto& m : ds.robots[base].measurements) {
      if (m.subject == i + 1) obs.push_back({m.utime, base, &m});
    }
  }
  std::stable_sort(obs.begin(), obs.end(),
                   [](const Obs& a, const Obs& b) { return a.utime < b.utime; });
  const auto& odo = s.tracks[i].poses;
  size_t ko = 0, kz = 0;
  while (ko < odo.size() && odo[ko].utime <= s.t_start) ++ko;
  while (kz < obs.size() && obs[kz].utime < s.t_start) ++kz;

  Accumulator acc_f, acc_o;
  RunOutput out;
  for (int64_t g : s.grid) {
    // Everything up to g, in time order (odometry first at equal times).
    while (true) {
      const int64_t to = ko < odo.size() ? odo[ko].utime : std::numeric_limits<int64_t>::max();
      const int64_t tz = kz < obs.size() ? obs[kz].utime : std::numeric_limits<int64_t>::max();
      if (std::min(to, tz) > g) break;
      if (to <= tz) {
        ekf.addOdometry(to, odo[ko].pose);
        ++ko;
        continue;
      }
      const Obs& e = obs[kz++];
      const fusion::RangeBearing z{e.m->range, e.m->bearing};
      const Eigen::Matrix2d R = s.noise.covariance(e.m->range);
      if (mode == Mode::kLandmark) {
        const auto& lm = ds.landmarks.at(e.m->subject);
        const Eigen::Matrix2d lc = lm.stddev.cwiseAbs2().asDiagonal();
        ekf.updateTarget(e.utime, z, R, lm.position, lc);
      } else {
        const auto base_pose = s.truth(base, e.utime);
        if (!base_pose) continue;  // the base's truth is missing (motion-capture dropout)
        if (e.observer == i) {
          ekf.updateTarget(e.utime, z, R, base_pose->translation(),
                           s.knownCov().topLeftCorner<2, 2>());
        } else {
          ekf.updateSeenBy(e.utime, z, R, PoseWithCovariance{*base_pose, s.knownCov()});
        }
      }
    }
    const auto truth = s.truth(i, ekf.utime());
    const auto fused = ekf.estimate();
    const auto pure = ekf.odometryOnly();
    if (truth) {
      acc_f.add(fused.pose, &fused.cov, *truth);
      acc_o.add(pure.pose, nullptr, *truth);
    }
    if (keep_traj) {
      out.fused_traj.push_back(fused.pose);
      out.odo_traj.push_back(pure.pose);
    }
  }
  out.fused = acc_f.result(mode != Mode::kOdometry);
  out.fused.counts = ekf.counts();
  out.odometry = acc_o.result(false);
  return out;
}

// All robots in one MultiRobotEkf.
std::vector<MethodErrors> runCooperative(const Setup& s, int plot_robot, std::vector<Pose2>* traj) {
  const MrclamDataset& ds = s.ds;
  const int n = ds.numRobots();
  fusion::MultiRobotEkf ekf(n, s.odo_noise, s.params.gate_probability);
  std::vector<Pose2> cur(n);
  std::vector<int64_t> cur_t(n, s.t_start);
  std::vector<size_t> next(n, 0);
  for (int i = 0; i < n; ++i) {
    const auto t0 = s.truth(i, s.t_start);
    if (!t0) throw std::runtime_error(ds.robots[i].name + ": no ground truth at the start time");
    ekf.setRobot(i, *t0, s.initialCov());
    cur[i] = s.tracks[i].at(s.t_start);
    const auto& odo = s.tracks[i].poses;
    while (next[i] < odo.size() && odo[next[i]].utime <= s.t_start) ++next[i];
  }
  // Moves robot i's prediction forward to time t along its odometry.
  auto advance = [&](int i, int64_t t) {
    const auto& odo = s.tracks[i].poses;
    while (next[i] < odo.size() && odo[next[i]].utime <= t) {
      ekf.predict(i, cur[i].between(odo[next[i]].pose));
      cur[i] = odo[next[i]].pose;
      cur_t[i] = odo[next[i]].utime;
      ++next[i];
    }
    if (t > cur_t[i] && next[i] < odo.size()) {
      const Pose2 p = fusion::interpolatePose(
          cur[i], odo[next[i]].pose, double(t - cur_t[i]) / double(odo[next[i]].utime - cur_t[i]));
      ekf.predict(i, cur[i].between(p));
      cur[i] = p;
      cur_t[i] = t;
    }
  };
  struct Obs {
    int64_t utime;
    int observer;
    const MrclamMeasurement* m;
  };
  std::vector<Obs> obs;
  for (int i = 0; i < n; ++i) {
    for (const auto& m : ds.robots[i].measurements) {
      if (m.utime >= s.t_start && (ds.isRobot(m.subject) || ds.landmarks.count(m.subject))) {
        obs.push_back({m.utime, i, &m});
      }
    }
  }
  std::stable_sort(obs.begin(), obs.end(),
                   [](const Obs& a, const Obs& b) { return a.utime < b.utime; });
  std::vector<Accumulator> acc(n);
  size_t kz = 0;
  for (int64_t g : s.grid) {
    for (; kz < obs.size() && obs[kz].utime <= g; ++kz) {
      const Obs& e = obs[kz];
      const fusion::RangeBearing z{e.m->range, e.m->bearing};
      const Eigen::Matrix2d R = s.noise.covariance(e.m->range);
      advance(e.observer, e.utime);
      if (ds.isRobot(e.m->subject)) {
        const int j = e.m->subject - 1;
        if (j == e.observer) continue;
        advance(j, e.utime);
        ekf.updateRelative(e.observer, j, z, R);
      } else {
        const auto& lm = ds.landmarks.at(e.m->subject);
        ekf.updateLandmark(e.observer, z, R, lm.position, lm.stddev.cwiseAbs2().asDiagonal());
      }
    }
    for (int i = 0; i < n; ++i) {
      advance(i, g);
      const auto truth = s.truth(i, cur_t[i]);
      const Eigen::Matrix3d c = ekf.covariance(i);
      if (truth) acc[i].add(ekf.pose(i), &c, *truth);
      if (traj && i == plot_robot) traj->push_back(ekf.pose(i));
    }
  }
  std::vector<MethodErrors> out(n);
  for (int i = 0; i < n; ++i) {
    out[i] = acc[i].result(true);
    out[i].counts = ekf.counts(i);
  }
  return out;
}

// Non-negative least squares y ~ a*x1 + b*x2 (two unknowns).
std::pair<double, double> fitNonNegative(const std::vector<double>& y,
                                         const std::vector<double>& x1,
                                         const std::vector<double>& x2) {
  double s11 = 0, s12 = 0, s22 = 0, b1 = 0, b2 = 0;
  for (size_t k = 0; k < y.size(); ++k) {
    s11 += x1[k] * x1[k];
    s12 += x1[k] * x2[k];
    s22 += x2[k] * x2[k];
    b1 += x1[k] * y[k];
    b2 += x2[k] * y[k];
  }
  const double det = s11 * s22 - s12 * s12;
  double a = 0, b = 0;
  if (det > 1e-12 * s11 * s22) {
    a = (b1 * s22 - b2 * s12) / det;
    b = (s11 * b2 - s12 * b1) / det;
  }
  if (a < 0 || b < 0 || det <= 1e-12 * s11 * s22) {
    // One of the two alone, whichever fits better.
    const double a1 = s11 > 0 ? std::max(0.0, b1 / s11) : 0.0;
    const double b1s = s22 > 0 ? std::max(0.0, b2 / s22) : 0.0;
    const double r1 = -2 * a1 * b1 + a1 * a1 * s11, r2 = -2 * b1s * b2 + b1s * b1s * s22;
    if (r1 <= r2) {
      a = a1;
      b = 0;
    } else {
      a = 0;
      b = b1s;
    }
  }
  return {a, b};
}

}  // namespace

Eigen::Matrix2d MeasurementNoise::covariance(double range) const {
  const double sr = range_inflation * (range_sigma_m + range_sigma_per_m * std::max(range, 0.0));
  const double sb = bearing_inflation * bearing_sigma_rad;
  return Eigen::Vector2d(sr * sr, sb * sb).asDiagonal();
}

namespace {

struct Residual {
  int64_t utime;
  int observer, subject;
  double range, dr, db;
};

// Median and 1.4826 MAD.
std::pair<double, double> robustCenterScale(const std::vector<double>& v) {
  const double med = median(v);
  std::vector<double> a;
  a.reserve(v.size());
  for (double x : v) a.push_back(std::fabs(x - med));
  return {med, 1.4826 * median(a)};
}

// Standard deviation of the values within 3 robust sigmas of the median.
double clippedStd(const std::vector<double>& v) {
  const auto [med, mad] = robustCenterScale(v);
  double s2 = 0.0;
  int n = 0;
  for (double x : v) {
    if (std::fabs(x - med) <= 3.0 * mad) {
      s2 += (x - med) * (x - med);
      ++n;
    }
  }
  return n > 1 ? std::sqrt(s2 / (n - 1)) : mad;
}

}  // namespace

MeasurementNoise estimateMeasurementNoise(const MrclamDataset& ds) {
  std::vector<Residual> res;
  for (int i = 0; i < ds.numRobots(); ++i) {
    for (const auto& m : ds.robots[i].measurements) {
      const auto obs = interpolateTrack(ds.robots[i].groundtruth, m.utime);
      if (!obs) continue;
      Eigen::Vector2d target;
      if (ds.isRobot(m.subject)) {
        const auto p = interpolateTrack(ds.robots[m.subject - 1].groundtruth, m.utime);
        if (!p) continue;
        target = p->translation();
      } else if (ds.landmarks.count(m.subject)) {
        target = ds.landmarks.at(m.subject).position;
      } else {
        continue;
      }
      if ((target - obs->translation()).norm() < 1e-6) continue;
      const Eigen::Vector2d h = fusion::predictRangeBearing(*obs, target);
      const Eigen::Vector2d r = fusion::rangeBearingResidual({m.range, m.bearing}, h);
      res.push_back({m.utime, i, m.subject, h.x(), r.x(), r.y()});
    }
  }
  MeasurementNoise n;
  n.samples = static_cast<int64_t>(res.size());
  if (res.size() < 30) {
    throw std::runtime_error(ds.directory + ": too few measurements with ground truth (" +
                             std::to_string(res.size()) + ") to estimate the measurement noise");
  }
  std::vector<double> dr, db;
  std::map<int, std::vector<double>> bins;  // range residuals per 1 m bin
  for (const auto& r : res) {
    dr.push_back(r.dr);
    db.push_back(r.db);
    bins[static_cast<int>(r.range)].push_back(r.dr);
  }
  const auto [rmed, rmad] = robustCenterScale(dr);
  const auto [bmed, bmad] = robustCenterScale(db);
  n.range_bias_m = rmed;
  n.bearing_bias_rad = bmed;
  n.bearing_sigma_rad = std::hypot(clippedStd(db), bmed);  // the bias is not modelled
  // Weighted least-squares line sigma = a + b r through the bins with >= 20 residuals.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [bin, v] : bins) {
    if (v.size() < 20) continue;
    const double w = double(v.size()), x = bin + 0.5, y = std::hypot(clippedStd(v), rmed);
    sw += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    sxy += w * x * y;
  }
  const double det = sw * sxx - sx * sx;
  if (sw > 0 && det > 1e-9 * sw * sxx) {
    n.range_sigma_per_m = std::max(0.0, (sw * sxy - sx * sy) / det);
    n.range_sigma_m = std::max(0.01, (sy - n.range_sigma_per_m * sx) / sw);
  } else {
    n.range_sigma_m = std::hypot(clippedStd(dr), rmed);
    n.range_sigma_per_m = 0.0;
  }
  // Lag-one correlation of consecutive (< 1 s apart) inlier residuals of the same pair.
  std::sort(res.begin(), res.end(), [](const Residual& a, const Residual& b) {
    return std::tie(a.observer, a.subject, a.utime) < std::tie(b.observer, b.subject, b.utime);
  });
  double srr = 0, sr0 = 0, sr1 = 0, sbb = 0, sb0 = 0, sb1 = 0;
  for (size_t k = 1; k < res.size(); ++k) {
    const Residual &a = res[k - 1], &b = res[k];
    if (a.observer != b.observer || a.subject != b.subject || b.utime - a.utime > 1000000) continue;
    const double sa = n.range_sigma_m + n.range_sigma_per_m * a.range;
    const double sb = n.range_sigma_m + n.range_sigma_per_m * b.range;
    const double ra = (a.dr - rmed) / sa, rb = (b.dr - rmed) / sb;
    if (std::fabs(ra) < 3 && std::fabs(rb) < 3) {
      srr += ra * rb;
      sr0 += ra * ra;
      sr1 += rb * rb;
    }
    const double ba = a.db - bmed, bb = b.db - bmed;
    if (std::fabs(ba) < 3 * bmad && std::fabs(bb) < 3 * bmad) {
      sbb += ba * bb;
      sb0 += ba * ba;
      sb1 += bb * bb;
    }
  }
  auto inflation = [](double rho) {
    rho = std::clamp(rho, 0.0, 0.9);
    return std::sqrt((1.0 + rho) / (1.0 - rho));
  };
  n.range_correlation = sr0 > 0 && sr1 > 0 ? srr / std::sqrt(sr0 * sr1) : 0.0;
  n.bearing_correlation = sb0 > 0 && sb1 > 0 ? sbb / std::sqrt(sb0 * sb1) : 0.0;
  n.range_inflation = inflation(n.range_correlation);
  n.bearing_inflation = inflation(n.bearing_correlation);
  (void)rmad;
  return n;
}

fusion::OdometryNoise estimateOdometryNoise(const MrclamDataset& ds, double window_s,
                                            double inflation) {
  std::vector<double> ex2, ey2, et2, dist, rot;
  const int64_t w = std::llround(window_s * 1e6);
  for (const auto& robot : ds.robots) {
    if (robot.odometry.size() < 2) continue;
    OdometryTrack track{integrateOdometry(robot.odometry, Pose2())};
    for (int64_t t = robot.odometry.front().utime; t + w <= robot.odometry.back().utime; t += w) {
      const auto ga = interpolateTrack(robot.groundtruth, t);
      const auto gb = interpolateTrack(robot.groundtruth, t + w);
      if (!ga || !gb) continue;
      const Pose2 d_odo = track.at(t).between(track.at(t + w));
      const Pose2 d_gt = ga->between(*gb);
      const Pose2 e = d_odo.between(d_gt);
      ex2.push_back(e.x * e.x);
      ey2.push_back(e.y * e.y);
      et2.push_back(e.theta * e.theta);
      dist.push_back(std::hypot(d_odo.x, d_odo.y));
      rot.push_back(std::fabs(d_odo.theta));
    }
  }
  if (ex2.size() < 10) {
    throw std::runtime_error(ds.directory + ": too few odometry windows with ground truth (" +
                             std::to_string(ex2.size()) + ") to estimate the odometry noise");
  }
  fusion::OdometryNoise n;
  std::tie(n.forward_per_m, n.forward_per_rad) = fitNonNegative(ex2, dist, rot);
  const std::vector<double> zero(dist.size(), 0.0);
  n.lateral_per_m = fitNonNegative(ey2, dist, zero).first;
  std::tie(n.heading_per_m, n.heading_per_rad) = fitNonNegative(et2, dist, rot);
  n = fusion::scaled(n, inflation);
  // A robot standing still still drifts a little in the data (time stamps, Vicon jitter).
  n.floor_variance = 1e-10;
  return n;
}

MrclamEvalResult evaluateMrclam(const MrclamDataset& ds, const MrclamEvalParams& params) {
  const int n = ds.numRobots();
  if (params.plot_robot < 0 || params.plot_robot >= n) {
    throw std::invalid_argument("plot_robot " + std::to_string(params.plot_robot) + " not in [0, " +
                                std::to_string(n) + ")");
  }
  Setup s{ds,
          params,
          params.measurement ? *params.measurement : estimateMeasurementNoise(ds),
          params.odometry ? *params.odometry : estimateOdometryNoise(ds),
          {},
          0,
          0,
          {}};
  s.t_start = std::numeric_limits<int64_t>::min();
  s.t_end = std::numeric_limits<int64_t>::max();
  for (const auto& r : ds.robots) {
    if (r.odometry.size() < 2) throw std::runtime_error(r.name + ": fewer than 2 odometry rows");
    s.tracks.push_back({integrateOdometry(r.odometry, Pose2())});
    s.t_start = std::max(s.t_start, r.odometry.front().utime);
    s.t_end = std::min(s.t_end, r.odometry.back().utime);
  }
  const int64_t period = std::max<int64_t>(1, std::llround(params.eval_period_s * 1e6));
  for (int64_t t = s.t_start; t <= s.t_end; t += period) s.grid.push_back(t);

  MrclamEvalResult res;
  res.measurement = s.noise;
  res.odometry = s.odo_noise;
  res.start_utime = s.t_start;
  res.duration_s = 1e-6 * double(s.t_end - s.t_start);
  res.misreads = ds.misreads();
  res.plot_robot = params.plot_robot;
  res.robots.resize(n);

  // The base for the plot robot's tether trajectory: the robot it exchanges most observations with.
  const int pr = params.plot_robot;
  int best = -1;
  size_t best_count = 0;
  for (int b = 0; b < n; ++b) {
    if (b == pr) continue;
    size_t c = 0;
    for (const auto& m : ds.robots[pr].measurements) c += m.subject == b + 1;
    for (const auto& m : ds.robots[b].measurements) c += m.subject == pr + 1;
    if (best < 0 || c > best_count) {
      best = b;
      best_count = c;
    }
  }
  res.plot_tether_base = std::max(best, 0);

  std::vector<Pose2> tr_odo, tr_tether, tr_lm, tr_coop;
  for (int i = 0; i < n; ++i) {
    RobotResult& rr = res.robots[i];
    rr.name = ds.robots[i].name;
    const bool plot = i == pr;
    const RunOutput lm = runSingle(s, i, Mode::kLandmark, -1, plot);
    rr.landmark = lm.fused;
    rr.odometry = lm.odometry;
    if (plot) {
      tr_lm = lm.fused_traj;
      tr_odo = lm.odo_traj;
    }
    rr.tether_by_base.assign(n, std::nullopt);
    int bases = 0;
    for (int b = 0; b < n; ++b) {
      if (b == i) continue;
      const bool keep = plot && b == res.plot_tether_base;
      const RunOutput t = runSingle(s, i, Mode::kTether, b, keep);
      rr.tether_by_base[b] = t.fused;
      if (keep) tr_tether = t.fused_traj;
      MethodErrors& m = rr.tether_mean;
      m.position_rmse_m += t.fused.position_rmse_m;
      m.heading_rmse_rad += t.fused.heading_rmse_rad;
      m.mean_nees += t.fused.mean_nees;
      m.nees_within_95 += t.fused.nees_within_95;
      m.samples += t.fused.samples;
      m.counts += t.fused.counts;
      ++bases;
    }
    if (bases > 0) {
      rr.tether_mean.position_rmse_m /= bases;
      rr.tether_mean.heading_rmse_rad /= bases;
      rr.tether_mean.mean_nees /= bases;
      rr.tether_mean.nees_within_95 /= bases;
    }
  }
  const auto coop = runCooperative(s, pr, &tr_coop);
  for (int i = 0; i < n; ++i) res.robots[i].cooperative = coop[i];

  for (size_t k = 0; k < s.grid.size(); ++k) {
    const auto truth = s.truth(pr, s.grid[k]);
    if (!truth) continue;
    TrajectorySample ts;
    ts.t = 1e-6 * double(s.grid[k] - s.t_start);
    ts.truth = *truth;
    ts.odometry = k < tr_odo.size() ? tr_odo[k] : Pose2();
    ts.tether = k < tr_tether.size() ? tr_tether[k] : Pose2();
    ts.landmark = k < tr_lm.size() ? tr_lm[k] : Pose2();
    ts.cooperative = k < tr_coop.size() ? tr_coop[k] : Pose2();
    res.trajectory.push_back(ts);
  }
  return res;
}

std::string markdownReport(const MrclamEvalResult& r) {
  std::ostringstream o;
  o << std::fixed;
  o << "# MRCLAM evaluation\n\n";
  o << std::setprecision(1) << "Duration " << r.duration_s << " s from utime " << r.start_utime
    << "; every estimate starts at the ground-truth pose at that time. Misread barcodes dropped: "
    << r.misreads << ".\n\n";
  o << std::setprecision(4) << "Measurement noise (from residuals against ground truth, "
    << r.measurement.samples << " measurements): range sigma " << r.measurement.range_sigma_m
    << " m + " << r.measurement.range_sigma_per_m << " x range (median residual "
    << r.measurement.range_bias_m << " m), bearing sigma " << r.measurement.bearing_sigma_rad
    << " rad (median residual " << r.measurement.bearing_bias_rad
    << " rad); consecutive residuals correlate (rho range " << r.measurement.range_correlation
    << ", bearing " << r.measurement.bearing_correlation << "), so the sigmas are inflated by "
    << r.measurement.range_inflation << " and " << r.measurement.bearing_inflation << ".\n\n";
  o << std::scientific << std::setprecision(2)
    << "Odometry noise (fitted, variance per m / per rad): forward " << r.odometry.forward_per_m
    << " m^2/m + " << r.odometry.forward_per_rad << " m^2/rad, lateral " << r.odometry.lateral_per_m
    << " m^2/m, heading " << r.odometry.heading_per_m << " rad^2/m + " << r.odometry.heading_per_rad
    << " rad^2/rad.\n\n"
    << std::fixed;
  o << "Position RMSE (m) / heading RMSE (rad); NEES is the mean 3-dof pose NEES (3 if "
       "consistent), in brackets the fraction of samples within the 95% chi-square bound. "
       "(b) is the mean over the choices of base robot.\n\n";
  o << "| robot | (a) odometry | (b) tether | (c) landmarks | (d) cooperative | NEES (b) | "
       "NEES (c) | NEES (d) | rejected (b/c/d) |\n";
  o << "|---|---|---|---|---|---|---|---|---|\n";
  auto cell = [&](const MethodErrors& m) {
    std::ostringstream c;
    c << std::fixed << std::setprecision(3) << m.position_rmse_m << " / " << m.heading_rmse_rad;
    return c.str();
  };
  auto nees = [&](const MethodErrors& m) {
    std::ostringstream c;
    c << std::fixed << std::setprecision(2) << m.mean_nees << " (" << std::setprecision(2)
      << m.nees_within_95 << ")";
    return c.str();
  };
  for (const auto& rr : r.robots) {
    o << "| " << rr.name << " | " << cell(rr.odometry) << " | " << cell(rr.tether_mean) << " | "
      << cell(rr.landmark) << " | " << cell(rr.cooperative) << " | " << nees(rr.tether_mean)
      << " | " << nees(rr.landmark) << " | " << nees(rr.cooperative) << " | "
      << rr.tether_mean.counts.rejected << " / " << rr.landmark.counts.rejected << " / "
      << rr.cooperative.counts.rejected << " |\n";
  }
  o << "\n## (b) virtual tether, per base robot\n\nPosition RMSE (m) of the robot in the row with "
       "the robot in the column as the known base; accepted/rejected observations.\n\n| robot |";
  for (const auto& rr : r.robots) o << " base " << rr.name << " |";
  o << "\n|---|";
  for (size_t k = 0; k < r.robots.size(); ++k) o << "---|";
  o << "\n";
  for (const auto& rr : r.robots) {
    o << "| " << rr.name << " |";
    for (const auto& t : rr.tether_by_base) {
      if (!t) {
        o << " - |";
      } else {
        o << " " << std::setprecision(3) << t->position_rmse_m << " (" << t->counts.accepted << "/"
          << t->counts.rejected << ") |";
      }
    }
    o << "\n";
  }
  return o.str();
}

std::string plotTrajectories(const MrclamEvalResult& r, const std::string& out_dir) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string name = r.robots.at(r.plot_robot).name;
  const fs::path dat = fs::path(out_dir) / ("trajectories_" + name + ".dat");
  const fs::path png = fs::path(out_dir) / ("trajectories_" + name + ".png");
  {
    std::ofstream f(dat);
    if (!f) throw std::runtime_error(dat.string() + ": cannot write");
    f << "# t truth_x truth_y odo_x odo_y tether_x tether_y landmark_x landmark_y coop_x coop_y\n";
    for (const auto& s : r.trajectory) {
      f << s.t << " " << s.truth.x << " " << s.truth.y << " " << s.odometry.x << " " << s.odometry.y
        << " " << s.tether.x << " " << s.tether.y << " " << s.landmark.x << " " << s.landmark.y
        << " " << s.cooperative.x << " " << s.cooperative.y << "\n";
    }
  }
  const fs::path gp = fs::path(out_dir) / ("trajectories_" + name + ".gp");
  {
    std::ofstream f(gp);
    f << "set terminal pngcairo size 1200,900\n"
      << "set output '" << png.string() << "'\n"
      << "set title 'MRCLAM " << name << ": ground truth and estimates'\n"
      << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nset key outside right\n"
      << "plot '" << dat.string() << "' u 2:3 w l lw 2 lc rgb 'black' t 'truth', "
      << "'' u 4:5 w l lc rgb 'red' t 'odometry', "
      << "'' u 6:7 w l lc rgb 'blue' t 'tether (base " << r.robots.at(r.plot_tether_base).name
      << ")', '' u 8:9 w l lc rgb 'dark-green' t 'landmarks', "
      << "'' u 10:11 w l lc rgb 'orange' t 'cooperative'\n";
  }
  const std::string cmd = "gnuplot '" + gp.string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run gnuplot");
  std::string output;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) output += buf;
  const int rc = pclose(p);
  if (rc != 0 || !fs::exists(png)) {
    throw std::runtime_error("gnuplot failed on " + gp.string() + ": " + output);
  }
  return png.string();
}

}  // namespace tether::datasets
