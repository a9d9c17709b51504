#include "landmarks/pose_posterior.h"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::landmarks {

PosePosterior::PosePosterior(std::vector<PoseObservation> observations, double outlier_fraction,
                             double image_area_px2, double min_sigma_px, double support_radius_m,
                             std::optional<PosePrior> prior)
    : obs_(std::move(observations)),
      eps_(outlier_fraction),
      area_(image_area_px2),
      min_var_(min_sigma_px * min_sigma_px),
      support_(support_radius_m),
      prior_(std::move(prior)) {
  if (!(eps_ > 0.0 && eps_ < 1.0) || !(area_ > 0.0) || !(support_ > 0.0)) {
    throw std::invalid_argument("PosePosterior: outlier fraction " + std::to_string(eps_) +
                                ", area " + std::to_string(area_) + ", support radius " +
                                std::to_string(support_) + " out of range");
  }
  for (const auto& o : obs_) {
    if (!o.model) throw std::invalid_argument("PosePosterior: observation without a model");
    if (!(o.search_area_px2 >= 0.0)) {
      throw std::invalid_argument("PosePosterior: search area " +
                                  std::to_string(o.search_area_px2) + " px^2: expected >= 0");
    }
  }
}

double PosePosterior::term(const PoseObservation& o, const Eigen::Vector3d& x, double var_extra,
                           Eigen::Vector3d* grad, double* resp, Eigen::Matrix3d* info) const {
  const double out = eps_ / areaOf(o);
  Eigen::Vector2d f;
  Eigen::Matrix<double, 2, 3> J;
  Eigen::Vector2d dgrad;
  double d = 0.0;  // distance to the landmark's support (m), from the same pass
  if (!o.model->predict(x(0), x(1), x(2) + o.heading_offset, &f, &J, &d, &dgrad)) {
    if (grad) grad->setZero();
    if (resp) *resp = 0.0;
    if (info) info->setZero();
    return std::log(out);
  }
  Eigen::Matrix2d S = o.model->covariance();
  S.diagonal().array() += min_var_ + var_extra;
  const Eigen::Matrix2d Si = S.inverse();
  const Eigen::Vector2d e = o.z - f;
  const double m2 = e.dot(Si * e);
  double logv = 0.0, dlogv = 0.0;  // log visibility and its derivative w.r.t. d
  if (d > support_) {
    const double t = (d - support_) / support_;
    logv = -0.5 * t * t;
    dlogv = -t / support_;
  }
  // log of (1 - eps) v N, computed in logs so far-off matches do not underflow to NaN.
  const double logg = std::log1p(-eps_) + logv - std::log(2.0 * common::kPi) -
                      0.5 * std::log(S.determinant()) - 0.5 * m2;
  const double lo = std::log(out);
  const double mx = std::max(logg, lo);
  const double lp = mx + std::log(std::exp(logg - mx) + std::exp(lo - mx));
  const double r = std::exp(logg - lp);  // responsibility of the Gaussian term
  const Eigen::Matrix<double, 3, 2> JtSi = J.transpose() * Si;
  if (grad) {
    // d log g / dx = e^T S^-1 J + dlogv * dd/dx (x, y only).
    Eigen::Vector3d gg = JtSi * e;
    gg(0) += dlogv * dgrad(0);
    gg(1) += dlogv * dgrad(1);
    *grad = r * gg;
  }
  if (resp) *resp = r;
  if (info) *info = JtSi * J;
  return lp;
}

double PosePosterior::logPosterior(const Eigen::Vector3d& x, Eigen::Vector3d* grad,
                                   double extra_sigma_px) const {
  const double var_extra = extra_sigma_px * extra_sigma_px;
  double lp = 0.0;
  if (grad) grad->setZero();
  Eigen::Vector3d g;
  for (const auto& o : obs_) {
    lp += term(o, x, var_extra, grad ? &g : nullptr, nullptr, nullptr);
    if (grad) *grad += g;
  }
  if (prior_) {
    Eigen::Vector3d dx = x - prior_->mean;
    dx(2) = common::angleDiff(x(2), prior_->mean(2));
    const Eigen::Vector3d Ld = prior_->information * dx;
    lp -= 0.5 * dx.dot(Ld);
    if (grad) *grad -= Ld;
  }
  return lp;
}

PosteriorSummary PosePosterior::summarize(const Eigen::Vector3d& x) const {
  PosteriorSummary s;
  for (const auto& o : obs_) {
    double r = 0.0;
    Eigen::Matrix3d info;
    const double lp = term(o, x, 0.0, nullptr, &r, &info);
    s.log_likelihood += lp;
    s.log_likelihood_ratio += lp + std::log(areaOf(o));
    s.responsibility.push_back(r);
    s.inliers += r > 0.5;
    s.information += r * info;
  }
  if (prior_) {
    Eigen::Vector3d dx = x - prior_->mean;
    dx(2) = common::angleDiff(x(2), prior_->mean(2));
    s.log_prior = -0.5 * dx.dot(prior_->information * dx);
    s.information += prior_->information;
  }
  return s;
}

}  // namespace tether::landmarks
