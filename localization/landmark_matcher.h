#pragma once
// Finding the learned landmarks of one heading group in a new image.
//
// Bottom-up (match): every attention candidate is compared with every landmark's templates in
// two stages. Stage 1 correlates coarse descriptors (blurred, subsampled, zero-mean unit-norm
// patches; the whole bank in one matrix product) to shortlist a few landmarks per candidate.
// Stage 2 maximizes the full template's normalized correlation (TM_CCOEFF_NORMED, sub-pixel, as
// the tracker did during learning) within a small radius of the candidate. A candidate is
// matched only when unambiguous: its best landmark reaches min_correlation and beats every other
// landmark by min_margin. A landmark claimed by several candidates keeps the best one.
//
// Top-down (matchNear): one landmark searched for around a predicted position with a given
// template, once a pose estimate exists.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "landmarks/attention.h"
#include "landmarks/landmark_map.h"
#include "localization/localizer_params.h"

namespace tether::localization {

struct LandmarkMatch {
  int landmark = -1;   // index into the heading group's landmarks
  Eigen::Vector2d uv;  // px, where it was found
  double correlation = 0.0;
  double margin = 1.0;  // over the next best landmark (1 when there was none)
  int candidate = -1;   // attention candidate it came from (-1: top-down)
};

// An image prepared once for matching against any number of heading groups.
struct PreparedImage {
  cv::Mat gray;        // 8-bit
  cv::Mat grayf;       // CV_32F copy, for the correlations: a view of a buffer
                       // padded on the right (the correlation reads past windows)
  cv::Mat sum, sqsum;  // CV_64F summed-area tables of gray and gray^2
  cv::Mat blurred;     // CV_32F, for the descriptors
  cv::Mat edges;       // CV_32F, the attention operator's edge map
  std::vector<landmarks::Candidate> candidates;
};

class LandmarkMatcher {
 public:
  // Precomputes the descriptors and templates of every landmark of `group`. `patch_half` is
  // the map's tracking.patch_half. Throws std::invalid_argument on a template of another size.
  LandmarkMatcher(const landmarks::HeadingMap& group, int patch_half, const MatcherParams& p);

  // Attention candidates (the map's operator with the matcher's candidate_* settings), the
  // edge map they come from and the blurred image.
  static PreparedImage prepare(const cv::Mat& gray, const landmarks::AttentionParams& attention,
                               const MatcherParams& p);
  static landmarks::AttentionParams candidateAttention(
      const landmarks::AttentionParams& map_attention, const MatcherParams& p);

  std::vector<LandmarkMatch> match(const PreparedImage& image) const {
    return match(image, p_.min_margin);
  }
  // The same with another margin (0: a candidate's best landmark even when another landmark,
  // e.g. the same picture's next tile, correlates as well).
  std::vector<LandmarkMatch> match(const PreparedImage& image, double min_margin) const;

  // Landmark `landmark` searched for with its template `template_index` within `radius` px of
  // `predicted`; nothing if the window leaves the image or the correlation is under
  // min_correlation.
  std::optional<LandmarkMatch> matchNear(const PreparedImage& image, int landmark,
                                         int template_index, const Eigen::Vector2d& predicted,
                                         int radius) const;

  int landmarkCount() const { return landmark_count_; }
  int templateCount() const { return static_cast<int>(owner_.size()); }

 private:
  // Descriptor of the blurred float image at uv (stride samples of the central region).
  void describe(const cv::Mat& blurred, const Eigen::Vector2d& uv, float* out) const;
  // Normalized correlation (TM_CCOEFF_NORMED) of template row t at every position of the
  // image region r (template top-left corners).
  void correlate(const PreparedImage& image, const cv::Rect& r, int t, cv::Mat* score) const;
  // Best correlation of template row t within radius of uv: score and position.
  std::optional<LandmarkMatch> refine(const PreparedImage& image, int t, const Eigen::Vector2d& uv,
                                      int radius) const;

  MatcherParams p_;
  int half_ = 8;
  int landmark_count_ = 0;
  std::vector<int> offsets_;  // descriptor sample offsets (px), one axis
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> bank_;  // rows: templates
  std::vector<int> owner_;                     // landmark of each bank row
  std::vector<int> first_row_;                 // first bank row of each landmark (rows are grouped)
  std::vector<cv::Mat> patches_;               // 8-bit template of each bank row
  std::vector<std::vector<float>> zero_mean_;  // each template minus its mean ...
  std::vector<double> norms_;                  // ... and the norm of that
};

}  // namespace tether::localization
