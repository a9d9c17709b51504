#include "landmarks/pose_posterior.h"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::landmarks {

PosePosterior::PosePosterior(std::vector<PoseObservation> observations, double outlier_fraction,
                             double image_area_px2, double min_sigma_px, double support_radius_m,
                             std::optional<PosePrior> prior, double tilt_sigma_px)
    : obs_(std::move(observations)),
      eps_(outlier_fraction),
      area_(image_area_px2),
      min_var_(min_sigma_px * min_sigma_px),
      support_(support_radius_m),
      prior_(std::move(prior)),
      tilt_sigma_px_(tilt_sigma_px) {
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

bool PosePosterior::predict(const PoseObservation& o, const Eigen::Vector3d& x, double var_extra,
                            Prediction* p) const {
  p->ok = o.model->predict(x(0), x(1), x(2) + o.heading_offset, &p->f, &p->J, &p->d, &p->dgrad);
  if (!p->ok) return false;
  Eigen::Matrix2d S = o.model->covariance();
  S.diagonal().array() += min_var_ + var_extra;
  p->Si = S.inverse();
  p->log_det = std::log(S.determinant());
  return true;
}

double PosePosterior::term(const PoseObservation& o, const Prediction& p, double shift_v,
                           Eigen::Vector3d* grad, double* resp, Eigen::Matrix3d* info) const {
  const double out = eps_ / areaOf(o);
  if (!p.ok) {
    if (grad) grad->setZero();
    if (resp) *resp = 0.0;
    if (info) info->setZero();
    return std::log(out);
  }
  const Eigen::Vector2d e = o.z - p.f - Eigen::Vector2d(0.0, shift_v);
  const double m2 = e.dot(p.Si * e);
  double logv = 0.0, dlogv = 0.0;  // log visibility and its derivative w.r.t. d
  if (p.d > support_) {
    const double t = (p.d - support_) / support_;
    logv = -0.5 * t * t;
    dlogv = -t / support_;
  }
  // log of (1 - eps) v N, computed in logs so far-off matches do not underflow to NaN.
  const double logg = std::log1p(-eps_) + logv - std::log(2.0 * common::kPi) - 0.5 * p.log_det -
                      0.5 * m2;
  const double lo = std::log(out);
  const double mx = std::max(logg, lo);
  const double lp = mx + std::log(std::exp(logg - mx) + std::exp(lo - mx));
  const double r = std::exp(logg - lp);  // responsibility of the Gaussian term
  const Eigen::Matrix<double, 3, 2> JtSi = p.J.transpose() * p.Si;
  if (grad) {
    // d log g / dx = e^T S^-1 J + dlogv * dd/dx (x, y only).
    Eigen::Vector3d gg = JtSi * e;
    gg(0) += dlogv * p.dgrad(0);
    gg(1) += dlogv * p.dgrad(1);
    *grad = r * gg;
  }
  if (resp) *resp = r;
  if (info) *info = JtSi * p.J;
  return lp;
}

std::vector<double> PosePosterior::viewShifts(const std::vector<Prediction>& pr,
                                              double* log_prior) const {
  std::vector<double> shift(obs_.size(), 0.0);
  *log_prior = 0.0;
  if (!(tilt_sigma_px_ > 0.0)) return shift;
  std::vector<char> done(obs_.size(), 0);
  for (size_t first = 0; first < obs_.size(); ++first) {
    if (done[first]) continue;
    std::vector<size_t> view;  // the observations of one image (one heading offset)
    for (size_t i = first; i < obs_.size(); ++i) {
      if (!done[i] && obs_[i].heading_offset == obs_[first].heading_offset) {
        view.push_back(i);
        done[i] = 1;
      }
    }
    // The MAP common vertical shift, weighting each match by its responsibility (two rounds
    // of expectation-maximization from no shift).
    double b = 0.0;
    for (int round = 0; round < 2; ++round) {
      double num = 0.0, den = 1.0 / (tilt_sigma_px_ * tilt_sigma_px_);
      for (size_t i : view) {
        if (!pr[i].ok) continue;
        double r = 0.0;
        term(obs_[i], pr[i], b, nullptr, &r, nullptr);
        const Eigen::Vector2d e = obs_[i].z - pr[i].f;
        num += r * (pr[i].Si * e)(1);
        den += r * pr[i].Si(1, 1);
      }
      b = num / den;
    }
    for (size_t i : view) shift[i] = b;
    *log_prior -= 0.5 * b * b / (tilt_sigma_px_ * tilt_sigma_px_);
  }
  return shift;
}

double PosePosterior::logPosterior(const Eigen::Vector3d& x, Eigen::Vector3d* grad,
                                   double extra_sigma_px) const {
  const double var_extra = extra_sigma_px * extra_sigma_px;
  std::vector<Prediction> pr(obs_.size());
  for (size_t i = 0; i < obs_.size(); ++i) predict(obs_[i], x, var_extra, &pr[i]);
  double lp = 0.0;
  // The shifts maximize the posterior for this x, so its gradient needs no term of theirs.
  const std::vector<double> shift = viewShifts(pr, &lp);
  if (grad) grad->setZero();
  Eigen::Vector3d g;
  for (size_t i = 0; i < obs_.size(); ++i) {
    lp += term(obs_[i], pr[i], shift[i], grad ? &g : nullptr, nullptr, nullptr);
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
  std::vector<Prediction> pr(obs_.size());
  for (size_t i = 0; i < obs_.size(); ++i) predict(obs_[i], x, 0.0, &pr[i]);
  double shift_prior = 0.0;
  const std::vector<double> shift = viewShifts(pr, &shift_prior);
  for (size_t i = 0; i < obs_.size(); ++i) {
    const PoseObservation& o = obs_[i];
    double r = 0.0;
    Eigen::Matrix3d info;
    const double lp = term(o, pr[i], shift[i], nullptr, &r, &info);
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
