#include "property/gp_field.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tether::property {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

struct Data {
  Eigen::MatrixXd x;
  Eigen::VectorXd y, sensor_var;
  double mean = 0.0, spread = 1.0;
};

Data prepare(const std::vector<FieldSample>& samples, const GpOptions& o) {
  if (samples.size() < 3) {
    throw std::invalid_argument("GP fit: " + std::to_string(samples.size()) +
                                " samples, at least 3 needed");
  }
  const auto n = static_cast<Eigen::Index>(samples.size());
  Data d;
  d.x.resize(2, n);
  d.y.resize(n);
  d.sensor_var.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& s = samples[static_cast<size_t>(i)];
    d.x.col(i) = s.position;
    d.y(i) = s.value;
    const double sd = std::max(s.sigma, o.min_noise);
    d.sensor_var(i) = sd * sd;
  }
  d.mean = d.y.mean();
  const double var = (d.y.array() - d.mean).square().mean();
  d.spread = std::sqrt(std::max(var, o.min_noise * o.min_noise));
  return d;
}

// g' S g at each sample, g the gradient of `first`'s mean.
Eigen::VectorXd inputNoise(const GpField& first, const std::vector<FieldSample>& samples) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector2d g = first.predict(samples[i].position).gradient;
    v(static_cast<Eigen::Index>(i)) = g.dot(samples[i].position_cov * g);
  }
  return v;
}

}  // namespace

double GpField::kernel(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double l = hyper_.length_scale;
  return hyper_.signal_sigma * hyper_.signal_sigma *
         std::exp(-(a - b).squaredNorm() / (2.0 * l * l));
}

void GpField::solve() {
  const Eigen::Index n = y_.size();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) k(i, j) = k(j, i) = kernel(x_.col(i), x_.col(j));
    k(i, i) += noise_(i);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(k);
  if (llt.info() != Eigen::Success) {
    log_ml_ = -std::numeric_limits<double>::infinity();
    return;
  }
  chol_l_ = llt.matrixL();
  const Eigen::VectorXd r = y_.array() - mean_;
  alpha_ = llt.solve(r);
  log_ml_ = -0.5 * r.dot(alpha_) - chol_l_.diagonal().array().log().sum() -
            0.5 * static_cast<double>(n) * kLog2Pi;
}

GpField GpField::fitWith(const std::vector<FieldSample>& samples, const GpHyper& hyper,
                         const GpOptions& options) {
  const Data d = prepare(samples, options);
  GpField f;
  f.x_ = d.x;
  f.y_ = d.y;
  f.mean_ = d.mean;
  f.hyper_ = hyper;
  f.noise_ = d.sensor_var;
  f.solve();
  if (options.input_noise) {
    f.noise_ = d.sensor_var + inputNoise(f, samples);
    f.solve();
  }
  return f;
}

GpField GpField::fit(const std::vector<FieldSample>& samples, const GpOptions& options) {
  const Data d = prepare(samples, options);
  auto best = [&](const Eigen::VectorXd& noise) {
    GpField f, top;
    f.x_ = d.x;
    f.y_ = d.y;
    f.mean_ = d.mean;
    f.noise_ = noise;
    top.log_ml_ = -std::numeric_limits<double>::infinity();
    for (double l : options.length_scales) {
      for (double s : options.signal_factors) {
        f.hyper_ = {l, s * d.spread};
        f.solve();
        if (f.log_ml_ > top.log_ml_) top = f;
      }
    }
    if (!std::isfinite(top.log_ml_)) throw std::runtime_error("GP fit: no candidate solved");
    return top;
  };
  GpField f = best(d.sensor_var);
  if (options.input_noise) f = best(d.sensor_var + inputNoise(f, samples));
  return f;
}

GpPrediction GpField::predict(const Eigen::Vector2d& p) const {
  const Eigen::Index n = y_.size();
  Eigen::VectorXd ks(n);
  Eigen::Vector2d grad = Eigen::Vector2d::Zero();
  const double l2 = hyper_.length_scale * hyper_.length_scale;
  for (Eigen::Index i = 0; i < n; ++i) {
    ks(i) = kernel(p, x_.col(i));
    grad -= alpha_(i) * ks(i) / l2 * (p - x_.col(i));
  }
  GpPrediction out;
  out.mean = mean_ + ks.dot(alpha_);
  out.gradient = grad;
  const Eigen::VectorXd v = chol_l_.triangularView<Eigen::Lower>().solve(ks);
  const double var = hyper_.signal_sigma * hyper_.signal_sigma - v.squaredNorm();
  out.sd = std::sqrt(std::max(var, 0.0));
  return out;
}

}  // namespace tether::property
