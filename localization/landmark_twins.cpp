#include "localization/landmark_twins.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace tether::localization {

namespace {

bool normalizedPatch(const cv::Mat& patch, Eigen::VectorXf* out) {
  if (patch.empty() || patch.type() != CV_8UC1) return false;
  out->resize(static_cast<Eigen::Index>(patch.total()));
  Eigen::Index k = 0;
  for (int r = 0; r < patch.rows; ++r)
    for (int c = 0; c < patch.cols; ++c) (*out)(k++) = patch.at<uint8_t>(r, c);
  out->array() -= out->mean();
  const float n = out->norm();
  if (!(n > 1e-3f)) return false;  // flat: correlates with nothing
  *out /= n;
  return true;
}

// The shift d, from the given start, with f(from + d) = uv at heading theta; false if the
// model does not get there (behind the camera, flat, or too far off).
bool solveShift(const landmarks::LandmarkPredictor& f, const Eigen::Vector2d& from, double theta,
                const Eigen::Vector2d& uv, Eigen::Vector2d d, double max_residual_px,
                Eigen::Vector2d* out) {
  for (int it = 0; it < 10; ++it) {
    Eigen::Vector2d at;
    Eigen::Matrix<double, 2, 3> J;
    if (!f.predict(from.x() + d.x(), from.y() + d.y(), theta, &at, &J)) return false;
    const Eigen::Vector2d r = uv - at;
    if (r.norm() < 0.05) break;
    const Eigen::Matrix2d A = J.leftCols<2>();
    if (std::abs(A.determinant()) < 1e-6) return false;
    Eigen::Vector2d step = A.fullPivLu().solve(r);
    if (step.norm() > 0.1) step *= 0.1 / step.norm();  // the model is smooth only locally
    d += step;
  }
  Eigen::Vector2d at;
  if (!f.predict(from.x() + d.x(), from.y() + d.y(), theta, &at)) return false;
  if ((uv - at).norm() > max_residual_px) return false;
  *out = d;
  return true;
}

}  // namespace

std::vector<std::vector<TwinShift>> findTwins(
    const landmarks::HeadingMap& group, const std::vector<landmarks::LandmarkPredictor>& predictors,
    const TwinParams& p) {
  const int nl = static_cast<int>(group.landmarks.size());
  std::vector<std::vector<TwinShift>> out(nl);
  // Every usable template as a row of zero mean and unit norm: correlations are a product.
  std::vector<std::pair<int, int>> refs;  // (landmark, template index) per row
  std::vector<Eigen::VectorXf> rows;
  for (int l = 0; l < nl; ++l) {
    const auto& ts = group.landmarks[l].templates;
    for (int i = 0; i < static_cast<int>(ts.size()); ++i) {
      Eigen::VectorXf v;
      if (!normalizedPatch(ts[i].patch, &v)) continue;
      if (!rows.empty() && v.size() != rows.front().size()) continue;
      refs.emplace_back(l, i);
      rows.push_back(std::move(v));
    }
  }
  if (rows.empty()) return out;
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size()), len = rows.front().size();
  Eigen::MatrixXf T(len, n);
  for (Eigen::Index k = 0; k < n; ++k) T.col(k) = rows[k];
  // Per pair of landmarks, their template pairs that correlate above min_correlation, in blocks
  // of rows (a dense-template map has tens of thousands of templates).
  struct Pair {
    float c;
    int mine, theirs;
  };
  std::vector<std::vector<Pair>> pairs(static_cast<size_t>(nl) * nl);
  constexpr Eigen::Index kBlock = 512;
  for (Eigen::Index b0 = 0; b0 < n; b0 += kBlock) {
    const Eigen::Index nb = std::min(kBlock, n - b0);
    const Eigen::MatrixXf C = T.middleCols(b0, nb).transpose() * T;  // nb x n
    for (Eigen::Index i = 0; i < nb; ++i) {
      const auto [l, ti] = refs[b0 + i];
      for (Eigen::Index j = 0; j < n; ++j) {
        const auto [t, tj] = refs[j];
        if (t != l && C(i, j) >= p.min_correlation)
          pairs[static_cast<size_t>(l) * nl + t].push_back({C(i, j), ti, tj});
      }
    }
  }
#pragma omp parallel for schedule(dynamic)
  for (int l = 0; l < nl; ++l) {
    const landmarks::LandmarkModel& lm = group.landmarks[l];
    for (int t = 0; t < nl; ++t) {
      std::vector<Pair>& cands = pairs[static_cast<size_t>(l) * nl + t];
      if (t == l || cands.empty()) continue;
      // The best-correlated template pair whose shift the twin's model reaches within its
      // support: two copies of a tiled picture seen in one image correlate best, but from that
      // pose the shift to the other copy may leave the map, while pairs seen a period apart
      // give it directly.
      std::sort(cands.begin(), cands.end(), [](const Pair& a, const Pair& b) { return a.c > b.c; });
      for (const Pair& c : cands) {
        const landmarks::LandmarkTemplate& mine = lm.templates[c.mine];
        const landmarks::LandmarkTemplate& theirs = group.landmarks[t].templates[c.theirs];
        const Eigen::Vector2d from(mine.x, mine.y);
        Eigen::Vector2d d;
        if (!solveShift(predictors[t], from, mine.theta, mine.uv,
                        Eigen::Vector2d(theirs.x, theirs.y) - from, p.max_residual_px, &d))
          continue;
        if (d.norm() < p.min_shift_m) continue;
        if (predictors[t].distanceToSupport(from.x() + d.x(), from.y() + d.y()) > p.max_support_m)
          continue;
        out[l].push_back({t, d});
        break;
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector2d> consensusShifts(const std::vector<Eigen::Vector2d>& shifts,
                                             double radius_m, int min_votes, int max_shifts) {
  std::vector<Eigen::Vector2d> out;
  std::vector<char> used(shifts.size(), 0);
  while (static_cast<int>(out.size()) < max_shifts) {
    int best = -1, best_votes = 0;
    for (size_t i = 0; i < shifts.size(); ++i) {
      if (used[i]) continue;
      int votes = 0;
      for (size_t j = 0; j < shifts.size(); ++j)
        votes += !used[j] && (shifts[j] - shifts[i]).norm() <= radius_m;
      if (votes > best_votes) {
        best = static_cast<int>(i);
        best_votes = votes;
      }
    }
    if (best < 0 || best_votes < min_votes) break;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    int n = 0;
    for (size_t j = 0; j < shifts.size(); ++j) {
      if (!used[j] && (shifts[j] - shifts[best]).norm() <= radius_m) {
        mean += shifts[j];
        ++n;
        used[j] = 1;
      }
    }
    out.push_back(mean / n);
  }
  return out;
}

}  // namespace tether::localization
