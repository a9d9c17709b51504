#include "fusion/gated_update.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fusion/chi_square.h"

namespace tether::fusion {

void GateCounts::add(const UpdateResult& r) {
  switch (r.status) {
    case UpdateResult::Status::kAccepted:
      ++accepted;
      break;
    case UpdateResult::Status::kRejected:
      ++rejected;
      break;
    case UpdateResult::Status::kTooOld:
      ++too_old;
      break;
    default:
      ++invalid;
      break;
  }
}

GateCounts& GateCounts::operator+=(const GateCounts& o) {
  accepted += o.accepted;
  rejected += o.rejected;
  too_old += o.too_old;
  invalid += o.invalid;
  return *this;
}

Gate::Gate(double probability) : probability_(probability) {
  if (probability >= 1.0 || std::isnan(probability)) {
    throw std::invalid_argument("Gate: probability must be < 1 (<= 0 disables), got " +
                                std::to_string(probability));
  }
  for (int d = 1; d <= 6; ++d) {
    thresholds_[d] =
        enabled() ? chiSquareQuantile(probability, d) : std::numeric_limits<double>::infinity();
  }
}

double Gate::threshold(int dof) const {
  if (!enabled()) return std::numeric_limits<double>::infinity();
  if (dof >= 1 && dof <= 6) return thresholds_[dof];
  return chiSquareQuantile(probability_, dof);
}

UpdateResult gatedUpdate(Eigen::VectorXd& x, Eigen::MatrixXd& P, const Eigen::VectorXd& nu,
                         const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, const Gate& gate) {
  UpdateResult res;
  res.dof = static_cast<int>(nu.size());
  const Eigen::MatrixXd PHt = P * H.transpose();
  Eigen::MatrixXd S = H * PHt + R;
  S = 0.5 * (S + S.transpose());
  Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 0.0) {
    res.status = UpdateResult::Status::kInvalid;
    return res;
  }
  res.mahalanobis2 = nu.dot(ldlt.solve(nu));
  if (!std::isfinite(res.mahalanobis2)) {
    res.status = UpdateResult::Status::kInvalid;
    return res;
  }
  if (res.mahalanobis2 > gate.threshold(res.dof)) {
    res.status = UpdateResult::Status::kRejected;
    return res;
  }
  const Eigen::MatrixXd K = ldlt.solve(PHt.transpose()).transpose();  // P H' S^-1
  x += K * nu;
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(P.rows(), P.cols()) - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose());
  res.status = UpdateResult::Status::kAccepted;
  return res;
}

}  // namespace tether::fusion
