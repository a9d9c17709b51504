#include "landmarks/attention.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace tether::landmarks {

void AttentionParams::validate() const {
  auto bad = [](const char* field, double v, const char* want) {
    throw std::invalid_argument(std::string("attention parameter ") + field + " = " +
                                std::to_string(v) + ": expected " + want);
  };
  if (!(presmooth_sigma_px >= 0.0 && presmooth_sigma_px < 20.0))
    bad("presmooth_sigma_px", presmooth_sigma_px, "0 <= value < 20");
  if (!(density_radius_px >= 1.0 && density_radius_px < 200.0))
    bad("density_radius_px", density_radius_px, "1 <= value < 200");
  if (!std::isfinite(threshold_sigmas)) bad("threshold_sigmas", threshold_sigmas, "finite");
  if (!(min_separation_px >= 1.0)) bad("min_separation_px", min_separation_px, ">= 1");
  if (border_px < 0) bad("border_px", border_px, ">= 0");
  if (max_candidates < 0) bad("max_candidates", max_candidates, ">= 0");
}

cv::Mat edgeMap(const cv::Mat& gray, const AttentionParams& p) {
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw std::invalid_argument("edgeMap: expected a non-empty 8-bit grey image");
  }
  cv::Mat f;
  gray.convertTo(f, CV_32F, 1.0 / 255.0);
  if (p.presmooth_sigma_px > 0.0) {
    cv::GaussianBlur(f, f, cv::Size(), p.presmooth_sigma_px, p.presmooth_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  cv::Mat gx, gy, mag;
  cv::Sobel(f, gx, CV_32F, 1, 0, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(f, gy, CV_32F, 0, 1, 3, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::magnitude(gx, gy, mag);
  return mag;
}

cv::Mat edgeDensity(const cv::Mat& gray, const AttentionParams& p) {
  return densityOfEdges(edgeMap(gray, p), p);
}

cv::Mat densityOfEdges(const cv::Mat& edges, const AttentionParams& p) {
  if (edges.empty() || edges.type() != CV_32FC1) {
    throw std::invalid_argument("densityOfEdges: expected a non-empty CV_32F edge map");
  }
  const double sigma = 0.5 * p.density_radius_px;
  cv::Mat density;
  cv::GaussianBlur(edges, density, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  return density;
}

std::vector<Candidate> densityMaxima(const cv::Mat& density, const AttentionParams& p) {
  if (density.empty() || density.type() != CV_32FC1) {
    throw std::invalid_argument("densityMaxima: expected a non-empty CV_32F image");
  }
  cv::Scalar mean, stddev;
  cv::meanStdDev(density, mean, stddev);
  const float level = static_cast<float>(mean[0] + p.threshold_sigmas * stddev[0]);
  // 3x3 local maxima (plateaus give several; separation below keeps the first of them).
  cv::Mat dil;
  cv::dilate(density, dil, cv::Mat::ones(3, 3, CV_8U));
  std::vector<Candidate> all;
  const int b = p.border_px;
  for (int r = b; r < density.rows - b; ++r) {
    const float* d = density.ptr<float>(r);
    const float* m = dil.ptr<float>(r);
    for (int c = b; c < density.cols - b; ++c) {
      if (d[c] >= m[c] && d[c] > level) {
        Candidate cand;
        cand.uv = {static_cast<double>(c), static_cast<double>(r)};
        // Sub-pixel position from a parabola through the neighbours, where they exist.
        if (c > 0 && c + 1 < density.cols) {
          const double l = d[c - 1], rr = d[c + 1], den = l - 2.0 * d[c] + rr;
          if (den < 0.0) cand.uv.x() += std::clamp(0.5 * (l - rr) / den, -0.5, 0.5);
        }
        if (r > 0 && r + 1 < density.rows) {
          const double up = density.at<float>(r - 1, c), dn = density.at<float>(r + 1, c);
          const double den = up - 2.0 * d[c] + dn;
          if (den < 0.0) cand.uv.y() += std::clamp(0.5 * (up - dn) / den, -0.5, 0.5);
        }
        cand.density = d[c];
        all.push_back(cand);
      }
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Candidate& a, const Candidate& b2) { return a.density > b2.density; });
  std::vector<Candidate> kept;
  const double sep2 = p.min_separation_px * p.min_separation_px;
  for (const Candidate& c : all) {
    bool clash = false;
    for (const Candidate& k : kept) {
      if ((k.uv - c.uv).squaredNorm() < sep2) {
        clash = true;
        break;
      }
    }
    if (clash) continue;
    kept.push_back(c);
    if (p.max_candidates > 0 && static_cast<int>(kept.size()) >= p.max_candidates) break;
  }
  return kept;
}

std::vector<Candidate> detectCandidates(const cv::Mat& gray, const AttentionParams& p) {
  p.validate();
  return densityMaxima(edgeDensity(gray, p), p);
}

}  // namespace tether::landmarks
