#include "landmarks/rbf_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::landmarks {
namespace {

void checkData(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double sigma, double lambda,
               const char* who) {
  const std::string w(who);
  if (X.rows() < 1 || X.cols() < 1) throw std::invalid_argument(w + ": no input points");
  if (Z.rows() != X.rows()) {
    throw std::invalid_argument(w + ": " + std::to_string(X.rows()) + " inputs but " +
                                std::to_string(Z.rows()) + " outputs");
  }
  if (Z.cols() < 1) throw std::invalid_argument(w + ": outputs have no components");
  if (!X.allFinite() || !Z.allFinite()) throw std::invalid_argument(w + ": non-finite data");
  if (!(sigma > 0.0 && std::isfinite(sigma))) {
    throw std::invalid_argument(w + ": kernel width sigma = " + std::to_string(sigma) +
                                ", expected > 0");
  }
  if (!(lambda > 0.0 && std::isfinite(lambda))) {
    throw std::invalid_argument(w + ": lambda = " + std::to_string(lambda) + ", expected > 0");
  }
}

Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& X) {
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd D(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    D(j, j) = 0.0;
    for (Eigen::Index i = j + 1; i < n; ++i)
      D(i, j) = D(j, i) = (X.row(i) - X.row(j)).squaredNorm();
  }
  return D;
}

// The parts of the regularized solve shared by fit and LOO: A Z, A 1, and (for LOO) diag(A).
struct Solve {
  Eigen::MatrixXd w;      // n x m weights, M Z
  Eigen::VectorXd bias;   // m
  Eigen::VectorXd mdiag;  // diag(M), filled when asked
};

bool solveRegularized(const Eigen::MatrixXd& K, const Eigen::MatrixXd& Z, double lambda,
                      bool want_diag, Solve* out) {
  const Eigen::Index n = K.rows();
  Eigen::MatrixXd R = K;
  R.diagonal().array() += lambda;
  Eigen::LLT<Eigen::MatrixXd> llt(R);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::MatrixXd AZ = llt.solve(Z);
  const Eigen::VectorXd A1 = llt.solve(Eigen::VectorXd::Ones(n));
  const double s = A1.sum();
  if (!(s > 0.0) || !AZ.allFinite()) return false;
  out->bias = (A1.transpose() * Z).transpose() / s;  // (1^T A Z) / (1^T A 1)
  out->w = AZ - A1 * out->bias.transpose();
  if (want_diag) {
    // diag(A) = squared column norms of L^-1.
    const Eigen::MatrixXd Linv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
    out->mdiag = Linv.colwise().squaredNorm().transpose() - A1.cwiseAbs2() / s;
    if (!(out->mdiag.minCoeff() > 0.0)) return false;
  }
  return true;
}

double medianNearestNeighbour(const Eigen::MatrixXd& D) {
  const Eigen::Index n = D.rows();
  std::vector<double> nn;
  nn.reserve(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i && D(i, j) > 0.0) best = std::min(best, D(i, j));
    if (std::isfinite(best)) nn.push_back(std::sqrt(best));
  }
  if (nn.empty()) return 0.0;
  std::nth_element(nn.begin(), nn.begin() + nn.size() / 2, nn.end());
  return nn[nn.size() / 2];
}

}  // namespace

Eigen::MatrixXd gaussianGram(const Eigen::MatrixXd& X, double sigma) {
  return (-squaredDistances(X) / (2.0 * sigma * sigma)).array().exp().matrix();
}

RbfModel RbfModel::fit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double sigma,
                       double lambda) {
  checkData(X, Z, sigma, lambda, "RbfModel::fit");
  Solve s;
  if (!solveRegularized(gaussianGram(X, sigma), Z, lambda, false, &s)) {
    throw std::runtime_error("RbfModel::fit: K + lambda I is not positive definite (sigma " +
                             std::to_string(sigma) + ", lambda " + std::to_string(lambda) + ")");
  }
  RbfModel m;
  m.centres_ = X;
  m.weights_ = s.w;
  m.bias_ = s.bias;
  m.sigma_ = sigma;
  m.lambda_ = lambda;
  return m;
}

RbfModel RbfModel::fromParts(Eigen::MatrixXd centres, Eigen::MatrixXd weights, Eigen::VectorXd bias,
                             double sigma, double lambda) {
  checkData(centres, weights, sigma, lambda, "RbfModel::fromParts");
  if (bias.size() != weights.cols() || !bias.allFinite()) {
    throw std::invalid_argument("RbfModel::fromParts: bias has " + std::to_string(bias.size()) +
                                " finite components, expected " + std::to_string(weights.cols()));
  }
  RbfModel m;
  m.centres_ = std::move(centres);
  m.weights_ = std::move(weights);
  m.bias_ = std::move(bias);
  m.sigma_ = sigma;
  m.lambda_ = lambda;
  return m;
}

Eigen::VectorXd RbfModel::predict(const Eigen::VectorXd& x, Eigen::MatrixXd* J) const {
  if (x.size() != centres_.cols()) {
    throw std::invalid_argument("RbfModel::predict: input of size " + std::to_string(x.size()) +
                                ", model expects " + std::to_string(centres_.cols()));
  }
  const double inv2s2 = 1.0 / (2.0 * sigma_ * sigma_);
  Eigen::VectorXd f = bias_;
  if (J) J->setZero(weights_.cols(), centres_.cols());
  for (Eigen::Index i = 0; i < centres_.rows(); ++i) {
    const Eigen::VectorXd d = x - centres_.row(i).transpose();
    const double k = std::exp(-d.squaredNorm() * inv2s2);
    f.noalias() += k * weights_.row(i).transpose();
    // d k / d x = -k (x - x_i) / sigma^2
    if (J) J->noalias() -= (2.0 * inv2s2 * k) * weights_.row(i).transpose() * d.transpose();
  }
  return f;
}

Eigen::MatrixXd looResiduals(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double sigma,
                             double lambda) {
  checkData(X, Z, sigma, lambda, "looResiduals");
  if (X.rows() < 3) throw std::invalid_argument("looResiduals: needs at least 3 points");
  Solve s;
  if (!solveRegularized(gaussianGram(X, sigma), Z, lambda, true, &s)) {
    throw std::runtime_error("looResiduals: K + lambda I is not positive definite (sigma " +
                             std::to_string(sigma) + ", lambda " + std::to_string(lambda) + ")");
  }
  return s.w.array().colwise() / s.mdiag.array();
}

Eigen::MatrixXd looResidualsBruteForce(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z,
                                       double sigma, double lambda) {
  checkData(X, Z, sigma, lambda, "looResidualsBruteForce");
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd E(n, Z.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::MatrixXd Xi(n - 1, X.cols()), Zi(n - 1, Z.cols());
    for (Eigen::Index j = 0, r = 0; j < n; ++j) {
      if (j == i) continue;
      Xi.row(r) = X.row(j);
      Zi.row(r++) = Z.row(j);
    }
    const RbfModel m = RbfModel::fit(Xi, Zi, sigma, lambda);
    E.row(i) = Z.row(i) - m.predict(X.row(i).transpose()).transpose();
  }
  return E;
}

HyperSearchResult selectHyperParameters(const Eigen::MatrixXd& X_all, const Eigen::MatrixXd& Z_all,
                                        const HyperSearchParams& p) {
  checkData(X_all, Z_all, 1.0, 1.0, "selectHyperParameters");
  if (X_all.rows() < 4) throw std::invalid_argument("selectHyperParameters: needs >= 4 points");
  // A seeded random subset keeps the search cost bounded (the paper samples LOO residuals too).
  Eigen::MatrixXd X = X_all, Z = Z_all;
  if (p.max_points > 0 && X_all.rows() > p.max_points) {
    std::vector<int> idx(X_all.rows());
    std::iota(idx.begin(), idx.end(), 0);
    std::mt19937_64 rng(p.seed);
    std::shuffle(idx.begin(), idx.end(), rng);
    idx.resize(p.max_points);
    std::sort(idx.begin(), idx.end());
    X.resize(p.max_points, X_all.cols());
    Z.resize(p.max_points, Z_all.cols());
    for (int r = 0; r < p.max_points; ++r) {
      X.row(r) = X_all.row(idx[r]);
      Z.row(r) = Z_all.row(idx[r]);
    }
  }
  const Eigen::MatrixXd D = squaredDistances(X);
  const double extent = (X.colwise().maxCoeff() - X.colwise().minCoeff()).maxCoeff();
  const double nn = medianNearestNeighbour(D);
  if (!(extent > 0.0) || !(nn > 0.0)) {
    throw std::invalid_argument("selectHyperParameters: all input points coincide");
  }
  const double lo_s = std::log(p.sigma_min_nn * nn);
  const double hi_s = std::log(std::max(p.sigma_max_extent * extent, 2.0 * p.sigma_min_nn * nn));
  const double lo_l = std::log(p.lambda_min), hi_l = std::log(p.lambda_max);

  HyperSearchResult best;
  best.loo_mse = std::numeric_limits<double>::infinity();
  best.points_used = static_cast<int>(X.rows());
  int evals = 0;
  Solve s;
  auto objective = [&](double log_sigma, double log_lambda) {
    ++evals;
    const double sigma = std::exp(log_sigma), lambda = std::exp(log_lambda);
    const Eigen::MatrixXd K = (-D / (2.0 * sigma * sigma)).array().exp().matrix();
    if (!solveRegularized(K, Z, lambda, true, &s)) return 1e30;
    const double mse = (s.w.array().colwise() / s.mdiag.array()).square().rowwise().sum().mean();
    if (!std::isfinite(mse)) return 1e30;
    if (mse < best.loo_mse) {
      best.loo_mse = mse;
      best.sigma = sigma;
      best.lambda = lambda;
    }
    return mse;
  };
  for (int i = 0; i < p.grid_sigma; ++i) {
    for (int j = 0; j < p.grid_lambda; ++j) {
      const double fs = p.grid_sigma > 1 ? (i + 0.5) / p.grid_sigma : 0.5;
      const double fl = p.grid_lambda > 1 ? (j + 0.5) / p.grid_lambda : 0.5;
      objective(lo_s + fs * (hi_s - lo_s), lo_l + fl * (hi_l - lo_l));
    }
  }
  if (p.max_evals > 0) {
    nlopt::opt opt(nlopt::LN_BOBYQA, 2);
    opt.set_lower_bounds({lo_s, lo_l});
    opt.set_upper_bounds({hi_s, hi_l});
    opt.set_maxeval(p.max_evals);
    opt.set_xtol_abs(1e-3);
    opt.set_initial_step({0.25 * (hi_s - lo_s) / std::max(1, p.grid_sigma),
                          0.25 * (hi_l - lo_l) / std::max(1, p.grid_lambda)});
    using Fn = decltype(objective);
    opt.set_min_objective([](const std::vector<double>& v, std::vector<double>&,
                             void* data) { return (*static_cast<Fn*>(data))(v[0], v[1]); },
                          &objective);
    std::vector<double> v = {std::log(best.sigma), std::log(best.lambda)};
    double f = 0.0;
    try {
      opt.optimize(v, f);
    } catch (const std::exception&) {
      // NLopt's roundoff-limited and similar stops still leave the best point seen in `best`.
    }
  }
  if (!std::isfinite(best.loo_mse)) {
    throw std::runtime_error("selectHyperParameters: no (sigma, lambda) gave a solvable system");
  }
  best.evaluations = evals;
  return best;
}

}  // namespace tether::landmarks
