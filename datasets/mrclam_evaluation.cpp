#include "datasets/mrclam_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "datasets/mrclam_odometry_track.h"
#include "fusion/chi_square.h"
#include "fusion/consistency.h"
#include "fusion/multi_robot_ekf.h"
#include "fusion/pose_ekf.h"
#include "fusion/range_bearing.h"

namespace tether::datasets {

using common::Pose2;
using common::PoseWithCovariance;

namespace {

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

}  // namespace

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

}  // namespace tether::datasets
