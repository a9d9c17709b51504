#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "landmarks/rbf_model.h"

using namespace tether::landmarks;

namespace {

Eigen::Vector2d smooth(double x, double y) {
  return {40.0 * std::sin(1.3 * x) + 25.0 * std::cos(0.9 * y) + 160.0, 30.0 * x * y - 10.0 * y};
}

void gridData(int n, double lo, double hi, Eigen::MatrixXd* X, Eigen::MatrixXd* Z, double noise,
              std::mt19937_64* rng) {
  X->resize(n * n, 2);
  Z->resize(n * n, 2);
  std::normal_distribution<double> g(0.0, noise);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = lo + (hi - lo) * i / (n - 1), y = lo + (hi - lo) * j / (n - 1);
      X->row(i * n + j) << x, y;
      Z->row(i * n + j) = smooth(x, y).transpose();
      if (noise > 0.0) Z->row(i * n + j) += Eigen::RowVector2d(g(*rng), g(*rng));
    }
}

}  // namespace

TEST_CASE("the RBF fit reproduces a known smooth function", "[rbf]") {
  std::mt19937_64 rng(7);
  Eigen::MatrixXd X, Z;
  gridData(15, 0.0, 2.0, &X, &Z, 0.0, &rng);
  const HyperSearchResult h = selectHyperParameters(X, Z, HyperSearchParams{});
  const RbfModel m = RbfModel::fit(X, Z, h.sigma, h.lambda);
  // Between the training points, inside the sampled square.
  std::uniform_real_distribution<double> u(0.1, 1.9);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double x = u(rng), y = u(rng);
    worst =
        std::max(worst, (m.predict(Eigen::Vector2d(x, y)) - smooth(x, y)).cwiseAbs().maxCoeff());
  }
  INFO("sigma " << h.sigma << " lambda " << h.lambda << " loo mse " << h.loo_mse);
  CHECK(worst < 0.05);  // px on a function spanning ~100 px
  CHECK(h.loo_mse < 0.01);
}

TEST_CASE("the RBF Jacobian matches a numerical derivative", "[rbf]") {
  std::mt19937_64 rng(3);
  Eigen::MatrixXd X, Z;
  gridData(6, -1.0, 1.0, &X, &Z, 0.5, &rng);
  const RbfModel m = RbfModel::fit(X, Z, 0.6, 1e-2);
  const Eigen::Vector2d x(0.13, -0.42);
  Eigen::MatrixXd J;
  m.predict(x, &J);
  REQUIRE(J.rows() == 2);
  REQUIRE(J.cols() == 2);
  const double h = 1e-6;
  for (int d = 0; d < 2; ++d) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e(d) = h;
    const Eigen::VectorXd num = (m.predict(x + e) - m.predict(x - e)) / (2 * h);
    CHECK((num - J.col(d)).norm() < 1e-5 * (1.0 + num.norm()));
  }
}

TEST_CASE("closed-form leave-one-out equals brute-force refitting", "[rbf]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  const int n = 40;
  Eigen::MatrixXd X(n, 2), Z(n, 2);
  std::normal_distribution<double> g(0.0, 2.0);
  for (int i = 0; i < n; ++i) {
    X.row(i) << u(rng), u(rng);
    Z.row(i) = smooth(X(i, 0), X(i, 1)).transpose() + Eigen::RowVector2d(g(rng), g(rng));
  }
  for (const auto& [sigma, lambda] :
       std::vector<std::pair<double, double>>{{0.3, 1e-3}, {0.8, 1e-2}, {1.5, 0.5}, {3.0, 1e-4}}) {
    const Eigen::MatrixXd fast = looResiduals(X, Z, sigma, lambda);
    const Eigen::MatrixXd slow = looResidualsBruteForce(X, Z, sigma, lambda);
    INFO("sigma " << sigma << " lambda " << lambda);
    CHECK((fast - slow).cwiseAbs().maxCoeff() < 1e-6 * (1.0 + slow.cwiseAbs().maxCoeff()));
    CHECK(slow.cwiseAbs().maxCoeff() > 0.1);  // a real comparison, not of zeros
  }
}

TEST_CASE("hyper-parameter selection minimizes the LOO error", "[rbf]") {
  std::mt19937_64 rng(5);
  Eigen::MatrixXd X, Z, Xn, Zn;
  gridData(12, 0.0, 2.0, &X, &Z, 0.0, &rng);
  gridData(12, 0.0, 2.0, &Xn, &Zn, 3.0, &rng);
  const HyperSearchResult clean = selectHyperParameters(X, Z, HyperSearchParams{});
  const HyperSearchResult noisy = selectHyperParameters(Xn, Zn, HyperSearchParams{});
  INFO("clean: sigma " << clean.sigma << " lambda " << clean.lambda << " mse " << clean.loo_mse);
  INFO("noisy: sigma " << noisy.sigma << " lambda " << noisy.lambda << " mse " << noisy.loo_mse);
  // The LOO error reflects the noise (variance 2 * 9 over both outputs) ...
  CHECK(clean.loo_mse < 0.05);
  CHECK(noisy.loo_mse > 15.0);
  CHECK(noisy.loo_mse < 30.0);
  // ... and the selected model smooths it: closer to the truth than the data are.
  const RbfModel fit = RbfModel::fit(Xn, Zn, noisy.sigma, noisy.lambda);
  double se = 0.0;
  for (int i = 0; i < Xn.rows(); ++i)
    se += (fit.predict(Xn.row(i).transpose()) - Z.row(i).transpose()).squaredNorm();
  CHECK(std::sqrt(se / Xn.rows()) < 0.6 * std::sqrt(18.0));
  // No tried neighbour of the optimum is better.
  for (double fs : {0.7, 1.4})
    for (double fl : {0.3, 3.0}) {
      const double mse = looResiduals(Xn, Zn, noisy.sigma * fs, noisy.lambda * fl)
                             .array()
                             .square()
                             .rowwise()
                             .sum()
                             .mean();
      CHECK(mse >= noisy.loo_mse * (1.0 - 1e-9));
    }
  CHECK(noisy.evaluations > 10);
}

TEST_CASE("RBF inputs are checked", "[rbf]") {
  Eigen::MatrixXd X(3, 2), Z(2, 2);
  X.setRandom();
  Z.setRandom();
  CHECK_THROWS_WITH(RbfModel::fit(X, Z, 1.0, 1.0), Catch::Contains("3 inputs but 2 outputs"));
  Eigen::MatrixXd Z3(3, 2);
  Z3.setRandom();
  CHECK_THROWS_WITH(RbfModel::fit(X, Z3, -1.0, 1.0), Catch::Contains("sigma"));
  Z3(1, 1) = std::nan("");
  CHECK_THROWS_WITH(RbfModel::fit(X, Z3, 1.0, 1.0), Catch::Contains("non-finite"));
  const RbfModel m = RbfModel::fit(X, Eigen::MatrixXd::Ones(3, 2), 1.0, 1.0);
  CHECK_THROWS_AS(m.predict(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}
