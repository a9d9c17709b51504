#include "localization/pose_posterior.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::localization {

PosePosterior::PosePosterior(std::vector<PoseObservation> observations, double outlier_fraction,
                             double image_area_px2, double min_sigma_px, double support_radius_m,
                             std::optional<PosePrior> prior, ViewAttitudePrior attitude)
    : obs_(std::move(observations)),
      eps_(outlier_fraction),
      area_(image_area_px2),
      min_var_(min_sigma_px * min_sigma_px),
      support_(support_radius_m),
      prior_(std::move(prior)),
      attitude_(attitude) {
  if (!(eps_ > 0.0 && eps_ < 1.0) || !(area_ > 0.0) || !(support_ > 0.0) ||
      !(attitude_.tilt_sigma_px >= 0.0) || !(attitude_.roll_sigma_rad >= 0.0)) {
    throw std::invalid_argument("PosePosterior: outlier fraction " + std::to_string(eps_) +
                                ", area " + std::to_string(area_) + ", support radius " +
                                std::to_string(support_) + " or attitude prior out of range");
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

double PosePosterior::term(const PoseObservation& o, const Prediction& p,
                           const Eigen::Vector2d& shift, Eigen::Vector3d* grad, double* resp,
                           Eigen::Matrix3d* info) const {
  const double out = eps_ / areaOf(o);
  if (!p.ok) {
    if (grad) grad->setZero();
    if (resp) *resp = 0.0;
    if (info) info->setZero();
    return std::log(out);
  }
  const Eigen::Vector2d e = o.z - p.f - shift;
  const double m2 = e.dot(p.Si * e);
  double logv = 0.0, dlogv = 0.0;  // log visibility and its derivative w.r.t. d
  if (p.d > support_) {
    const double t = (p.d - support_) / support_;
    logv = -0.5 * t * t;
    dlogv = -t / support_;
  }
  // log of (1 - eps) v N, computed in logs so far-off matches do not underflow to NaN.
  const double logg =
      std::log1p(-eps_) + logv - std::log(2.0 * common::kPi) - 0.5 * p.log_det - 0.5 * m2;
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

ViewAttitude PosePosterior::solveAttitude(const std::vector<Prediction>& pr,
                                          const std::vector<size_t>& view) const {
  const ViewAttitudePrior& ap = attitude_;
  const bool tilt = ap.tilt_sigma_px > 0.0, roll = ap.roll_sigma_rad > 0.0;
  ViewAttitude a;
  a.heading_offset = obs_[view.front()].heading_offset;
  // The MAP attitude, weighting each match by its responsibility, from a level camera. The
  // shift is linear in (b, rho): shift = A (b, rho), A = [0, -(v - cy); 1, u - cx].
  for (int round = 0; round < 2; ++round) {
    Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    N(0, 0) = tilt ? 1.0 / (ap.tilt_sigma_px * ap.tilt_sigma_px) : 1.0;
    N(1, 1) = roll ? 1.0 / (ap.roll_sigma_rad * ap.roll_sigma_rad) : 1.0;
    for (size_t i : view) {
      if (!pr[i].ok) continue;
      double r = 0.0;
      term(obs_[i], pr[i], a.shiftAt(pr[i].f, ap), nullptr, &r, nullptr);
      Eigen::Matrix2d A;
      A << 0.0, -(pr[i].f.y() - ap.cy), 1.0, pr[i].f.x() - ap.cx;
      if (!tilt) A.col(0).setZero();
      if (!roll) A.col(1).setZero();
      const Eigen::Matrix2d AtSi = A.transpose() * pr[i].Si;
      N += r * AtSi * A;
      rhs += r * AtSi * (obs_[i].z - pr[i].f);
    }
    const Eigen::Vector2d sol = N.ldlt().solve(rhs);
    a.shift_px = sol(0);
    a.roll_rad = sol(1);
  }
  return a;
}

std::vector<ViewAttitude> PosePosterior::solveAttitudes(const std::vector<Prediction>& pr,
                                                        std::vector<Eigen::Vector2d>* shift,
                                                        double* log_prior) const {
  shift->assign(obs_.size(), Eigen::Vector2d::Zero());
  *log_prior = 0.0;
  std::vector<ViewAttitude> out;
  if (!(attitude_.tilt_sigma_px > 0.0) && !(attitude_.roll_sigma_rad > 0.0)) return out;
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
    const ViewAttitude a = solveAttitude(pr, view);
    for (size_t i : view)
      (*shift)[i] = pr[i].ok ? a.shiftAt(pr[i].f, attitude_) : Eigen::Vector2d::Zero();
    if (attitude_.tilt_sigma_px > 0.0)
      *log_prior -= 0.5 * std::pow(a.shift_px / attitude_.tilt_sigma_px, 2);
    if (attitude_.roll_sigma_rad > 0.0)
      *log_prior -= 0.5 * std::pow(a.roll_rad / attitude_.roll_sigma_rad, 2);
    out.push_back(a);
  }
  return out;
}

std::vector<PosePosterior::Prediction> PosePosterior::predictAll(const Eigen::Vector3d& x,
                                                                 double var_extra) const {
  std::vector<Prediction> pr(obs_.size());
  for (size_t i = 0; i < obs_.size(); ++i) predict(obs_[i], x, var_extra, &pr[i]);
  return pr;
}

std::vector<ViewAttitude> PosePosterior::attitudes(const Eigen::Vector3d& x) const {
  std::vector<Eigen::Vector2d> shift;
  double lp = 0.0;
  return solveAttitudes(predictAll(x, 0.0), &shift, &lp);
}

double PosePosterior::logPosterior(const Eigen::Vector3d& x, Eigen::Vector3d* grad,
                                   double extra_sigma_px) const {
  const std::vector<Prediction> pr = predictAll(x, extra_sigma_px * extra_sigma_px);
  double lp = 0.0;
  // The attitudes maximize the posterior for this x, so its gradient needs no term of theirs.
  std::vector<Eigen::Vector2d> shift;
  solveAttitudes(pr, &shift, &lp);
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
  const std::vector<Prediction> pr = predictAll(x, 0.0);
  double shift_prior = 0.0;
  std::vector<Eigen::Vector2d> shift;
  solveAttitudes(pr, &shift, &shift_prior);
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

}  // namespace tether::localization
