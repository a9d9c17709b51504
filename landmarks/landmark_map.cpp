#include "landmarks/landmark_map.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/angle.h"
#include "landmarks/heading_warp.h"

namespace tether::landmarks {

Eigen::Vector2d LandmarkModel::predict(double x, double y) const {
  return rbf.predict(Eigen::Vector2d(x, y));
}

Eigen::Vector2d LandmarkModel::predict(double x, double y, double theta,
                                       Eigen::Matrix<double, 2, 3>* J) const {
  Eigen::MatrixXd Jxy;
  const Eigen::Vector2d uv0 = rbf.predict(Eigen::Vector2d(x, y), J ? &Jxy : nullptr);
  const double dtheta = common::angleDiff(theta, reference_theta);
  Eigen::Matrix2d Juv;
  Eigen::Vector2d Jt;
  const Eigen::Vector2d uv =
      warpPixelByTurn(uv0, dtheta, camera, J ? &Juv : nullptr, J ? &Jt : nullptr);
  if (J) {
    J->leftCols<2>() = Juv * Jxy;
    J->col(2) = Jt;
  }
  return uv;
}

double LandmarkModel::distanceToSupport(double x, double y) const {
  const Eigen::MatrixXd& c = rbf.centres();
  if (c.rows() == 0) return std::numeric_limits<double>::infinity();
  return std::sqrt((c.rowwise() - Eigen::RowVector2d(x, y)).rowwise().squaredNorm().minCoeff());
}

const LandmarkTemplate& LandmarkModel::nearestTemplate(double x, double y) const {
  if (templates.empty()) throw std::logic_error("LandmarkModel: no templates");
  size_t best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < templates.size(); ++i) {
    const double d = std::hypot(templates[i].x - x, templates[i].y - y);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return templates[best];
}

const HeadingMap* LandmarkMap::nearestHeading(double theta) const {
  const HeadingMap* best = nullptr;
  double bd = std::numeric_limits<double>::infinity();
  for (const auto& h : headings) {
    const double d = std::abs(common::angleDiff(theta, h.reference_theta));
    if (d < bd) {
      bd = d;
      best = &h;
    }
  }
  return best;
}

int LandmarkMap::landmarkCount() const {
  int n = 0;
  for (const auto& h : headings) n += static_cast<int>(h.landmarks.size());
  return n;
}

}  // namespace tether::landmarks
