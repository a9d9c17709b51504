#pragma once
// Gaussian radial-basis-function regularization (Poggio and Girosi), the landmark models of the
// paper's eq. 1.2:
//   f(x) = b + sum_i w_i k(x, x_i),   k(x, x') = exp(-|x - x'|^2 / (2 sigma^2)),
// with the weights minimizing  sum_i |z_i - f(x_i)|^2 + lambda |f|^2_H  (one centre per training
// point). The constant b is left unpenalized (the "polynomial term" of RBF regularization), so far
// from the data f returns to the mean observation rather than to zero; it costs nothing in the
// closed-form leave-one-out identity. Inputs are d-dimensional, outputs m-dimensional; all outputs
// share sigma and lambda.
//
// Leave-one-out residuals in closed form: with A = (K + lambda I)^-1 and
// M = A - A 1 1^T A / (1^T A 1), the weights are w = M Z, and the LOO residual of point i is
//   e_i = z_i - f_{-i}(x_i) = (M Z)_i / M_ii,
// exactly what refitting without point i gives (tested against brute force).

#include <Eigen/Core>
#include <cstdint>

namespace tether::landmarks {

class RbfModel {
 public:
  RbfModel() = default;
  // Fits to X (n x d inputs) and Z (n x m outputs). Throws std::invalid_argument on bad sizes,
  // non-finite values or sigma/lambda <= 0, std::runtime_error if the system is singular.
  static RbfModel fit(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double sigma,
                      double lambda);
  // From stored parts (a map file); validates sizes and values like fit().
  static RbfModel fromParts(Eigen::MatrixXd centres, Eigen::MatrixXd weights, Eigen::VectorXd bias,
                            double sigma, double lambda);

  // f(x) (m) and, if J is given, df/dx (m x d).
  Eigen::VectorXd predict(const Eigen::VectorXd& x, Eigen::MatrixXd* J = nullptr) const;

  const Eigen::MatrixXd& centres() const { return centres_; }  // n x d
  const Eigen::MatrixXd& weights() const { return weights_; }  // n x m
  const Eigen::VectorXd& bias() const { return bias_; }        // m
  double sigma() const { return sigma_; }
  double lambda() const { return lambda_; }
  int inputDim() const { return static_cast<int>(centres_.cols()); }
  int outputDim() const { return static_cast<int>(weights_.cols()); }
  int size() const { return static_cast<int>(centres_.rows()); }

 private:
  Eigen::MatrixXd centres_, weights_;
  Eigen::VectorXd bias_;
  double sigma_ = 1.0, lambda_ = 1.0;
};

// The Gram matrix K_ij = k(x_i, x_j).
Eigen::MatrixXd gaussianGram(const Eigen::MatrixXd& X, double sigma);

// Leave-one-out residuals (n x m) in closed form (one factorization, no refit).
// Throws std::runtime_error if K + lambda I is not positive definite.
Eigen::MatrixXd looResiduals(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double sigma,
                             double lambda);
// The same by refitting n times without each point: the reference for tests.
Eigen::MatrixXd looResidualsBruteForce(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z,
                                       double sigma, double lambda);

struct HyperSearchParams {
  // Search box, relative to the data: sigma in [sigma_min_nn * median nearest-neighbour spacing,
  // sigma_max_extent * largest extent of the inputs]; lambda absolute (the kernel peaks at 1).
  double sigma_min_nn = 0.5;
  double sigma_max_extent = 3.0;
  double lambda_min = 1e-6;
  double lambda_max = 10.0;
  int grid_sigma = 6;  // coarse log grid first (the LOO error can have several minima) ...
  int grid_lambda = 4;
  int max_evals = 30;    // ... then NLopt BOBYQA from the best grid point, in log space
  int max_points = 160;  // select on a seeded random subset when there are more points
  uint64_t seed = 1;
};

struct HyperSearchResult {
  double sigma = 0.0;
  double lambda = 0.0;
  double loo_mse = 0.0;  // mean over points of |e_i|^2 at the optimum (on the points searched)
  int evaluations = 0;
  int points_used = 0;
};

// Kernel width and lambda minimizing the mean squared closed-form LOO residual.
HyperSearchResult selectHyperParameters(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z,
                                        const HyperSearchParams& p);

}  // namespace tether::landmarks
