#pragma once
// Consistency helpers: normalised estimation error squared (NEES) and its chi-square bounds.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <utility>

#include "common/pose2.h"

namespace tether::fusion {

// e' P^-1 e for an error e and covariance P (any dimension; P must be positive definite).
inline double nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& cov) {
  return error.dot(cov.ldlt().solve(error));
}

// NEES of a pose estimate against the truth (heading difference wrapped).
inline double poseNees(const common::Pose2& estimate, const Eigen::Matrix3d& cov,
                       const common::Pose2& truth) {
  const Eigen::Vector3d e = common::poseError(estimate, truth);
  return e.dot(cov.ldlt().solve(e));
}

// Two-sided bounds (probability `confidence`) for the *average* NEES of `runs` independent
// runs of a `dim`-dimensional state: the average times runs is chi-square with runs*dim dof.
std::pair<double, double> averageNeesBounds(int dim, int runs, double confidence = 0.95);

}  // namespace tether::fusion
