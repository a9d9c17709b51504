#include "landmarks/landmark_predictor.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/angle.h"

namespace tether::landmarks {
namespace {

constexpr double kCutoff = 37.0;  // exp(-37) = 8.5e-17

}  // namespace

LandmarkPredictor::LandmarkPredictor(const LandmarkModel& model)
    : reference_theta_(model.reference_theta),
      camera_(model.camera),
      covariance_(model.cv_covariance) {
  const Eigen::MatrixXd& c = model.rbf.centres();
  const Eigen::MatrixXd& w = model.rbf.weights();
  const Eigen::Index n = c.rows();
  cx_.resize(n);
  cy_.resize(n);
  wu_.resize(n);
  wv_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    cx_[i] = c(i, 0);
    cy_[i] = c(i, 1);
    wu_[i] = w(i, 0);
    wv_[i] = w(i, 1);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    x_min_ = std::min(x_min_, cx_[i]);
    x_max_ = std::max(x_max_, cx_[i]);
    y_min_ = std::min(y_min_, cy_[i]);
    y_max_ = std::max(y_max_, cy_[i]);
  }
  bu_ = model.rbf.bias()(0);
  bv_ = model.rbf.bias()(1);
  inv2s2_ = 1.0 / (2.0 * model.rbf.sigma() * model.rbf.sigma());
}

Eigen::Vector2d LandmarkPredictor::predictAtReference(double x, double y, Eigen::Matrix2d* J,
                                                      std::pair<double, size_t>* nearest) const {
  double u = bu_, v = bv_;
  double uxs = 0.0, uys = 0.0, vxs = 0.0, vys = 0.0;  // sums of w k (x - c)
  const size_t n = cx_.size();
  double best = std::numeric_limits<double>::infinity();
  size_t at = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dx = x - cx_[i], dy = y - cy_[i];
    const double d2 = dx * dx + dy * dy;
    if (d2 < best) {
      best = d2;
      at = i;
    }
    const double q = d2 * inv2s2_;
    if (q > kCutoff) continue;  // a kernel value under 1e-16: nothing at any weight seen
    const double k = std::exp(-q);
    const double ku = k * wu_[i], kv = k * wv_[i];
    u += ku;
    v += kv;
    if (J) {
      uxs += ku * dx;
      uys += ku * dy;
      vxs += kv * dx;
      vys += kv * dy;
    }
  }
  if (J) {
    // d k / d x = -k (x - c) / sigma^2 = -2 inv2s2 k (x - c).
    const double g = -2.0 * inv2s2_;
    (*J) << g * uxs, g * uys, g * vxs, g * vys;
  }
  if (nearest) *nearest = {best, at};
  return {u, v};
}

bool LandmarkPredictor::predict(double x, double y, double theta, Eigen::Vector2d* uv,
                                Eigen::Matrix<double, 2, 3>* J, double* support,
                                Eigen::Vector2d* support_grad) const {
  Eigen::Matrix2d Jxy;
  std::pair<double, size_t> nearest;
  const Eigen::Vector2d uv0 =
      predictAtReference(x, y, J ? &Jxy : nullptr, support ? &nearest : nullptr);
  if (support) {
    *support = std::sqrt(nearest.first);
    if (support_grad) {
      if (cx_.empty() || *support < 1e-12) {
        support_grad->setZero();
      } else {
        *support_grad =
            Eigen::Vector2d(x - cx_[nearest.second], y - cy_[nearest.second]) / *support;
      }
    }
  }
  const double d = common::angleDiff(theta, reference_theta_);
  const double c = std::cos(d), s = std::sin(d);
  const double a = (uv0.x() - camera_.cx) / camera_.fx;
  const double b = (uv0.y() - camera_.cy) / camera_.fy;
  double a2, b2;
  if (!turnNormalised(a, b, c, s, &a2, &b2)) return false;
  *uv = {camera_.cx + camera_.fx * a2, camera_.cy + camera_.fy * b2};
  if (J) {
    const double den = c - a * s, inv2 = 1.0 / (den * den);
    // d(uv')/d(uv0): the pinhole turn's Jacobian (heading_warp.cpp).
    Eigen::Matrix2d Juv;
    Juv << inv2, 0.0, camera_.fy * b * s * inv2 / camera_.fx, 1.0 / den;
    const double num = a * c + s, dnum = -a * s + c, dden = -s - a * c;
    J->leftCols<2>() = Juv * Jxy;
    (*J)(0, 2) = camera_.fx * (dnum * den - num * dden) * inv2;
    (*J)(1, 2) = camera_.fy * (-b * dden) * inv2;
  }
  return true;
}

bool LandmarkPredictor::nearSupport(double x, double y, double radius) const {
  return x >= x_min_ - radius && x <= x_max_ + radius && y >= y_min_ - radius &&
         y <= y_max_ + radius;
}

double LandmarkPredictor::distanceToSupport(double x, double y, Eigen::Vector2d* grad) const {
  double best = std::numeric_limits<double>::infinity();
  size_t at = 0;
  for (size_t i = 0; i < cx_.size(); ++i) {
    const double d2 = (x - cx_[i]) * (x - cx_[i]) + (y - cy_[i]) * (y - cy_[i]);
    if (d2 < best) {
      best = d2;
      at = i;
    }
  }
  const double d = std::sqrt(best);
  if (grad) {
    if (cx_.empty() || d < 1e-12) {
      grad->setZero();
    } else {
      *grad = Eigen::Vector2d(x - cx_[at], y - cy_[at]) / d;
    }
  }
  return d;
}

}  // namespace tether::landmarks
