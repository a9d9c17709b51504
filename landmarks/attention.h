#pragma once
// The attention operator (paper §1.5, Sim and Dudek): landmark candidates are the local maxima of
// edge density. The edge map is the gradient magnitude with no threshold, so weak edges count; the
// density is that map under a Gaussian window; a candidate is a local maximum of the density that
// exceeds the density's image mean by t standard deviations.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace tether::landmarks {

struct AttentionParams {
  double presmooth_sigma_px = 1.0;  // Gaussian blur before the Sobel gradient (noise)
  double density_radius_px = 15.0;  // window radius; the Gaussian's sigma is half of it
  double threshold_sigmas = 1.0;    // t: keep maxima above mean + t * stddev of the density
  double min_separation_px = 8.0;   // two candidates are at least this far apart
  int border_px = 18;               // no candidate closer than this to the image border
  int max_candidates = 0;           // strongest first; 0 keeps all

  void validate() const;  // throws std::invalid_argument naming the field and value
};

struct Candidate {
  Eigen::Vector2d uv;  // px, column then row
  double density = 0.0;
};

// Gradient magnitude of an 8-bit grey image (CV_32F, same size), no threshold.
cv::Mat edgeMap(const cv::Mat& gray, const AttentionParams& p);
// Edge density: the edge map under the Gaussian window (CV_32F).
cv::Mat edgeDensity(const cv::Mat& gray, const AttentionParams& p);
// The same from an edge map already computed (edgeMap's output).
cv::Mat densityOfEdges(const cv::Mat& edges, const AttentionParams& p);
// Local maxima of a CV_32F density image above mean + t * stddev, at least min_separation_px
// apart (the stronger wins), outside the border band, sorted by decreasing density.
std::vector<Candidate> densityMaxima(const cv::Mat& density, const AttentionParams& p);
// The whole operator on one grey image: the landmark candidates.
std::vector<Candidate> detectCandidates(const cv::Mat& gray, const AttentionParams& p);

}  // namespace tether::landmarks
