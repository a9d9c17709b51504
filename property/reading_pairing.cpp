#include "property/reading_pairing.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace tether::property {
namespace {

struct Placed {
  Eigen::Vector2d fused, odometry;
  Eigen::Matrix2d cov;
};

// The pose at t by linear interpolation (covariance of the nearer one); none outside the record.
std::optional<Placed> poseAt(const std::vector<PoseRecord>& poses, int64_t t) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const PoseRecord& p, int64_t u) { return p.utime < u; });
  if (it == poses.end() || (it == poses.begin() && it->utime != t)) return std::nullopt;
  if (it->utime == t) return Placed{it->fused, it->odometry, it->fused_cov};
  const PoseRecord& a = *(it - 1);
  const PoseRecord& b = *it;
  const double w = static_cast<double>(t - a.utime) / static_cast<double>(b.utime - a.utime);
  return Placed{(1 - w) * a.fused + w * b.fused, (1 - w) * a.odometry + w * b.odometry,
                w < 0.5 ? a.fused_cov : b.fused_cov};
}

struct Stop {
  Eigen::Vector2d position = Eigen::Vector2d::Zero(), first = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double sum = 0.0, sigma = 0.0;
  int n = 0;
};

FieldSample sampleOf(const Stop& s) {
  FieldSample f;
  f.position = s.position / s.n;
  f.position_cov = s.cov / s.n;
  f.value = s.sum / s.n;
  f.sigma = s.sigma / std::sqrt(static_cast<double>(s.n));
  return f;
}

}  // namespace

Pairing pairReadings(const std::vector<PoseRecord>& poses,
                     const std::vector<PropertyReading>& readings, PoseSource source,
                     const PairingOptions& o) {
  std::vector<PropertyReading> sorted = readings;
  std::sort(sorted.begin(), sorted.end(),
            [](const PropertyReading& a, const PropertyReading& b) { return a.utime < b.utime; });
  const auto half = static_cast<int64_t>(std::llround(o.window_s * 1e6));
  Pairing out;
  std::optional<Stop> stop;
  auto close = [&] {
    if (stop) out.samples.push_back(sampleOf(*stop));
    stop.reset();
  };
  for (const auto& r : sorted) {
    const auto here = poseAt(poses, r.utime);
    const auto before = poseAt(poses, r.utime - half);
    const auto after = poseAt(poses, r.utime + half);
    if (!here || !before || !after) {
      ++out.unpaired;
      close();
      continue;
    }
    const double speed = (after->fused - before->fused).norm() / (2.0 * o.window_s);
    if (speed > o.max_speed) {
      ++out.moving;
      close();
      continue;
    }
    ++out.still;
    const bool fused = source == PoseSource::kFused;
    const Eigen::Vector2d p = fused ? here->fused : here->odometry;
    if (stop && (p - stop->first).norm() > o.stop_radius) close();
    if (!stop) {
      stop = Stop{};
      stop->first = p;
    }
    stop->position += p;
    if (fused) stop->cov += here->cov;
    stop->sum += r.value;
    stop->sigma = std::max(stop->sigma, r.sigma);
    ++stop->n;
  }
  close();
  return out;
}

}  // namespace tether::property
