#include "sim/chessboard_views.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "common/angle.h"

namespace tether::sim {

namespace {

// The board's outline including its white border, in the board frame (z = 0).
std::array<Eigen::Vector3d, 4> outline(const Chessboard& b) {
  const double s = b.square_m, m = (1.0 + b.margin_squares) * s;
  const double x1 = (b.inner_cols - 1) * s + m, y1 = (b.inner_rows - 1) * s + m;
  return {Eigen::Vector3d(-m, -m, 0), Eigen::Vector3d(x1, -m, 0), Eigen::Vector3d(x1, y1, 0),
          Eigen::Vector3d(-m, y1, 0)};
}

// Reflectance of the board at (x, y) of its frame; negative outside it.
double boardAt(const Chessboard& b, double x, double y) {
  const double s = b.square_m, m = (1.0 + b.margin_squares) * s;
  if (x < -m || y < -m || x > (b.inner_cols - 1) * s + m || y > (b.inner_rows - 1) * s + m)
    return -1.0;
  const double i = std::floor(x / s) + 1, j = std::floor(y / s) + 1;  // squares from the edge
  if (i < 0 || j < 0 || i > b.inner_cols || j > b.inner_rows) return b.white;  // the border
  return (static_cast<long>(i + j) % 2 == 0) ? b.black : b.white;
}

}  // namespace

std::vector<BoardPlacement> chessboardPlacements(const common::Pose2& camera,
                                                 const CameraModel& model, const Chessboard& board,
                                                 int count, uint64_t seed) {
  // The user frames the board in the camera's own image: the true camera's view counts.
  const CameraPose3 cam = trueCameraPose(camera, model);
  const common::CameraIntrinsics k = model.trueIntrinsics();
  // Distances for a 60 deg lens, scaled with the focal length in image widths.
  const double scale = (k.fx / model.width) / (0.5 / std::tan(common::deg2rad(30.0)));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d centre((board.inner_cols - 1) * 0.5 * board.square_m,
                               (board.inner_rows - 1) * 0.5 * board.square_m, 0.0);
  std::vector<BoardPlacement> out;
  for (int attempt = 0; static_cast<int>(out.size()) < count && attempt < 1000 * count; ++attempt) {
    const double d = scale * (0.35 + 0.45 * u(rng));
    const double ax = common::deg2rad(80.0 * (u(rng) - 0.5));
    const double ay = common::deg2rad(80.0 * (u(rng) - 0.5));
    const double az = common::deg2rad(50.0 * (u(rng) - 0.5));
    const Eigen::Matrix3d r_cb = (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    const double pu = model.width * (0.1 + 0.8 * u(rng)), pv = model.height * (0.1 + 0.8 * u(rng));
    const Eigen::Vector3d at(d * (pu - k.cx) / k.fx, d * (pv - k.cy) / k.fy, d);
    const Eigen::Vector3d t = at - r_cb * centre;
    BoardPlacement p;
    p.rotation = cam.rotation * r_cb;
    p.origin = cam.position + cam.rotation * t;
    // The whole outline (its edges bow under lens distortion) at least 10 px inside the image.
    const auto corners = outline(board);
    bool inside = true;
    for (int e = 0; e < 4 && inside; ++e)
      for (int i = 0; i < 10 && inside; ++i) {
        const Eigen::Vector3d q = corners[e] + (corners[(e + 1) % 4] - corners[e]) * (i / 10.0);
        const auto uv = projectPoint(cam, model, p.rotation * q + p.origin);
        inside = uv && uv->x() > 10 && uv->y() > 10 && uv->x() < model.width - 11 &&
                 uv->y() < model.height - 11;
      }
    if (inside) out.push_back(p);
  }
  return out;
}

RadianceOverlay chessboardOverlay(const Chessboard& board, const BoardPlacement& placement) {
  return [board, placement](const LevelView& view, cv::Mat* radiance) {
    const Eigen::Vector3d fwd(std::cos(view.yaw), std::sin(view.yaw), 0.0);
    const Eigen::Vector3d right(std::sin(view.yaw), -std::cos(view.yaw), 0.0);
    const Eigen::Vector3d down(0.0, 0.0, -1.0);
    // The board's outline in the view, for the pixels to visit.
    double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
    for (const Eigen::Vector3d& q : outline(board)) {
      const Eigen::Vector3d c = placement.rotation * q + placement.origin - view.position;
      const double z = c.dot(fwd);
      if (z <= 1e-3) return;  // behind the camera: the board is not held in front of it
      const double u = view.k.cx + view.k.fx * c.dot(right) / z;
      const double v = view.k.cy + view.k.fy * c.dot(down) / z;
      u0 = std::min(u0, u);
      u1 = std::max(u1, u);
      v0 = std::min(v0, v);
      v1 = std::max(v1, v);
    }
    const int i0 = std::max(0, static_cast<int>(std::floor(u0)) - 1);
    const int i1 = std::min(view.width - 1, static_cast<int>(std::ceil(u1)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor(v0)) - 1);
    const int j1 = std::min(view.height - 1, static_cast<int>(std::ceil(v1)) + 1);
    const Eigen::Vector3d n = placement.rotation.col(2);
    const double plane = n.dot(placement.origin - view.position);
    const Eigen::Matrix3d to_board = placement.rotation.transpose();
    constexpr int kSub = 3;
    for (int j = j0; j <= j1; ++j) {
      float* row = radiance->ptr<float>(j);
      for (int i = i0; i <= i1; ++i) {
        double sum = 0.0;
        int hits = 0;
        for (int sj = 0; sj < kSub; ++sj)
          for (int si = 0; si < kSub; ++si) {
            const double du = i + (si + 0.5) / kSub - 0.5, dv = j + (sj + 0.5) / kSub - 0.5;
            const Eigen::Vector3d d = fwd + right * ((du - view.k.cx) / view.k.fx) +
                                      down * ((dv - view.k.cy) / view.k.fy);
            const double den = n.dot(d);
            if (std::abs(den) < 1e-12) continue;
            const double t = plane / den;
            if (t <= 0) continue;
            const Eigen::Vector3d b = to_board * (view.position + t * d - placement.origin);
            const double r = boardAt(board, b.x(), b.y());
            if (r < 0) continue;
            sum += r;
            ++hits;
          }
        if (hits > 0) {
          row[i] = static_cast<float>((sum + (kSub * kSub - hits) * row[i]) / (kSub * kSub));
        }
      }
    }
  };
}

std::vector<cv::Mat> renderChessboardViews(const World& world, const common::Pose2& camera,
                                           const CameraModel& model, const Chessboard& board,
                                           const std::vector<BoardPlacement>& placements,
                                           const RenderEffects& effects, std::mt19937_64* rng) {
  std::vector<cv::Mat> out;
  for (const BoardPlacement& p : placements) {
    const cv::Mat sensor =
        renderSensorImage(world, camera, model, {}, effects, rng, chessboardOverlay(board, p));
    out.push_back(jpegRoundTrip(sensor, model.errors.jpeg_quality));
  }
  return out;
}

common::CameraCalibration trueCalibration(const CameraModel& model) {
  common::CameraCalibration c;
  c.width = model.width;
  c.height = model.height;
  c.intrinsics = model.trueIntrinsics();
  const LensDistortion& d = model.errors.distortion;
  c.distortion = {d.k1, d.k2, d.p1, d.p2, d.k3};
  c.source = "simulator truth";
  return c;
}

}  // namespace tether::sim
