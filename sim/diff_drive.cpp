#include "sim/diff_drive.h"

#include <algorithm>
#include <cmath>

namespace tether::sim {

namespace {
double approach(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}
}  // namespace

common::Pose2 integrateArc(const common::Pose2& p, double v, double omega, double dt) {
  const double dth = omega * dt;
  if (std::abs(dth) < 1e-9) {
    const double mid = p.theta + 0.5 * dth;
    return {p.x + v * dt * std::cos(mid), p.y + v * dt * std::sin(mid), p.theta + dth};
  }
  const double r = v / omega;
  return {p.x + r * (std::sin(p.theta + dth) - std::sin(p.theta)),
          p.y - r * (std::cos(p.theta + dth) - std::cos(p.theta)), p.theta + dth};
}

DiffDrive::DiffDrive(const DiffDriveParams& params, const common::Pose2& start)
    : params_(params), pose_(start) {}

bool DiffDrive::setCommand(const DriveCommand& cmd) {
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.omega) || std::abs(cmd.v) > params_.reject_v ||
      std::abs(cmd.omega) > params_.reject_omega) {
    return false;
  }
  cmd_.v = std::clamp(cmd.v, -params_.max_v, params_.max_v);
  cmd_.omega = std::clamp(cmd.omega, -params_.max_omega, params_.max_omega);
  return true;
}

common::Pose2 DiffDrive::propose(double dt, std::mt19937_64* rng, WheelTravel* travel,
                                 double* v_out, double* omega_out) const {
  const double v = approach(v_, cmd_.v, params_.max_accel * dt);
  const double w = approach(omega_, cmd_.omega, params_.max_alpha * dt);
  double tv = v, tw = w;
  if (rng && (v != 0.0 || w != 0.0)) {
    std::normal_distribution<double> n(0.0, 1.0);
    tv *= 1.0 + params_.v_noise * n(*rng);
    tw *= 1.0 + params_.omega_noise * n(*rng);
  }
  if (travel) {
    const double d = tv * dt, dth = tw * dt;
    travel->left = d - 0.5 * params_.wheelbase * dth;
    travel->right = d + 0.5 * params_.wheelbase * dth;
  }
  if (v_out) *v_out = v;
  if (omega_out) *omega_out = w;
  return integrateArc(pose_, tv, tw, dt);
}

void DiffDrive::commit(const common::Pose2& pose, double v, double omega) {
  pose_ = pose;
  v_ = v;
  omega_ = omega;
}

}  // namespace tether::sim
