#include "localization/landmark_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "landmarks/correlation_peak.h"

namespace tether::localization {
namespace {

constexpr int kMaxBlock = 16;  // widest block of correlation outputs (crossCorrelateBlock)

// Zero mean, unit norm (all zero when flat: it then correlates with nothing).
void normalise(float* v, int n) {
  double mean = 0.0;
  for (int i = 0; i < n; ++i) mean += v[i];
  mean /= n;
  double ss = 0.0;
  for (int i = 0; i < n; ++i) {
    v[i] = static_cast<float>(v[i] - mean);
    ss += static_cast<double>(v[i]) * v[i];
  }
  const double norm = std::sqrt(ss);
  const float inv = norm > 1e-6 ? static_cast<float>(1.0 / norm) : 0.0f;
  for (int i = 0; i < n; ++i) v[i] *= inv;
}

cv::Mat blurFloat(const cv::Mat& gray8, double sigma) {
  cv::Mat f;
  gray8.convertTo(f, CV_32F);
  if (sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  return f;
}

// 4 W consecutive outputs of the cross-correlation of a side x side template t with the image
// at a (rows `step` floats apart), in W vector registers through all the taps (GCC and Clang
// vector extensions: SSE on x86-64, NEON on ARM). Reads up to 4 W - 1 floats past the last
// output's window: prepare() pads the image on the right.
typedef float Float4 __attribute__((vector_size(16)));

template <int W>
void crossCorrelateBlock(const float* a, size_t step, const float* t, int side, float* out) {
  Float4 acc[W] = {};
  for (int i = 0; i < side; ++i, a += step, t += side) {
    for (int j = 0; j < side; ++j) {
      const float w = t[j];
      for (int k = 0; k < W; ++k) {
        Float4 v;
        std::memcpy(&v, a + j + 4 * k, sizeof v);  // unaligned load
        acc[k] += w * v;
      }
    }
  }
  std::memcpy(out, acc, sizeof acc);
}

// One output row of `cols` correlations into out[0, cols), in register blocks of 16, 12, 8 or 4
// outputs (a plain loop over the row, loading and storing its sums at every tap, took twice as
// long).
void crossCorrelateRow(const float* a, size_t step, const float* t, int side, int cols,
                       float* out) {
  int x0 = 0;
  for (; cols - x0 > 12; x0 += 16) crossCorrelateBlock<4>(a + x0, step, t, side, out + x0);
  if (cols - x0 > 8)
    crossCorrelateBlock<3>(a + x0, step, t, side, out + x0);
  else if (cols - x0 > 4)
    crossCorrelateBlock<2>(a + x0, step, t, side, out + x0);
  else if (cols - x0 > 0)
    crossCorrelateBlock<1>(a + x0, step, t, side, out + x0);
}

#if defined(__x86_64__)
// The same row with 8-wide AVX registers where the processor has them: each output sums the
// same products in the same order (no fused multiply-add), so the scores are the same.
typedef float Float8 __attribute__((vector_size(32)));

__attribute__((target("avx"))) void crossCorrelateRowAvx(const float* a0, size_t step,
                                                         const float* t0, int side, int cols,
                                                         float* out) {
  for (int x0 = 0; x0 < cols; x0 += 16) {
    const float* a = a0 + x0;
    const float* t = t0;
    Float8 lo = {}, hi = {};
    for (int i = 0; i < side; ++i, a += step, t += side) {
      for (int j = 0; j < side; ++j) {
        const float w = t[j];
        Float8 v0, v1;
        std::memcpy(&v0, a + j, sizeof v0);  // unaligned loads
        std::memcpy(&v1, a + j + 8, sizeof v1);
        lo += w * v0;
        hi += w * v1;
      }
    }
    std::memcpy(out + x0, &lo, sizeof lo);
    std::memcpy(out + x0 + 8, &hi, sizeof hi);
  }
}
#endif

void correlateRow(const float* a, size_t step, const float* t, int side, int cols, float* out) {
#if defined(__x86_64__)
  static const bool avx = __builtin_cpu_supports("avx");
  if (avx) return crossCorrelateRowAvx(a, step, t, side, cols, out);
#endif
  crossCorrelateRow(a, step, t, side, cols, out);
}

}  // namespace

LandmarkMatcher::LandmarkMatcher(const landmarks::HeadingMap& group, int patch_half,
                                 const MatcherParams& p)
    : p_(p), half_(patch_half), landmark_count_(static_cast<int>(group.landmarks.size())) {
  p_.validate();
  if (half_ < 2) {
    throw std::invalid_argument("LandmarkMatcher: patch_half " + std::to_string(half_) +
                                ": expected >= 2");
  }
  // The descriptor keeps clear of the patch border, where blurring the template alone and
  // blurring the whole image differ.
  const int inner = std::max(1, half_ - static_cast<int>(std::ceil(p_.descriptor_blur_px)));
  for (int o = -inner; o <= inner; o += p_.descriptor_stride) offsets_.push_back(o);
  const int side = 2 * half_ + 1;
  const int dim = static_cast<int>(offsets_.size() * offsets_.size());
  int rows = 0;
  for (const landmarks::LandmarkModel& lm : group.landmarks)
    rows += static_cast<int>(lm.templates.size());
  bank_.resize(rows, dim);
  int r = 0;
  for (int l = 0; l < landmark_count_; ++l) {
    first_row_.push_back(r);
    for (const landmarks::LandmarkTemplate& t : group.landmarks[l].templates) {
      if (t.patch.rows != side || t.patch.cols != side || t.patch.type() != CV_8UC1) {
        throw std::invalid_argument(
            "LandmarkMatcher: landmark " + std::to_string(group.landmarks[l].id) + " of heading " +
            std::to_string(group.heading_id) + " has a " + std::to_string(t.patch.cols) + "x" +
            std::to_string(t.patch.rows) + " template, expected " + std::to_string(side) + "x" +
            std::to_string(side));
      }
      const cv::Mat b = blurFloat(t.patch, p_.descriptor_blur_px);
      float* out = bank_.row(r).data();
      int k = 0;
      for (int oy : offsets_)
        for (int ox : offsets_) out[k++] = b.at<float>(half_ + oy, half_ + ox);
      normalise(out, dim);
      owner_.push_back(l);
      patches_.push_back(t.patch);
      // Zero-mean template and its norm, for the correlation in refine().
      std::vector<float> z(static_cast<size_t>(side) * side);
      double mean = 0.0;
      for (int yy = 0; yy < side; ++yy)
        for (int xx = 0; xx < side; ++xx) mean += t.patch.at<uint8_t>(yy, xx);
      mean /= z.size();
      double ss = 0.0;
      for (int yy = 0; yy < side; ++yy)
        for (int xx = 0; xx < side; ++xx) {
          const double d = t.patch.at<uint8_t>(yy, xx) - mean;
          z[static_cast<size_t>(yy) * side + xx] = static_cast<float>(d);
          ss += d * d;
        }
      zero_mean_.push_back(std::move(z));
      norms_.push_back(std::sqrt(ss));
      ++r;
    }
  }
  first_row_.push_back(r);
}

landmarks::AttentionParams LandmarkMatcher::candidateAttention(
    const landmarks::AttentionParams& map_attention, const MatcherParams& p) {
  landmarks::AttentionParams a = map_attention;
  if (p.candidate_density_radius_px > 0.0) a.density_radius_px = p.candidate_density_radius_px;
  if (p.candidate_min_separation_px > 0.0) a.min_separation_px = p.candidate_min_separation_px;
  a.threshold_sigmas = p.candidate_threshold_sigmas;
  return a;
}

PreparedImage LandmarkMatcher::prepare(const cv::Mat& gray,
                                       const landmarks::AttentionParams& attention,
                                       const MatcherParams& p) {
  PreparedImage im;
  im.gray = gray;
  // Padded on the right, so that correlation blocks may read past any window.
  cv::Mat padded(gray.rows, gray.cols + kMaxBlock, CV_32F, cv::Scalar(0));
  im.grayf = padded(cv::Rect(0, 0, gray.cols, gray.rows));
  gray.convertTo(im.grayf, CV_32F);
  cv::integral(gray, im.sum, im.sqsum, CV_64F, CV_64F);
  im.blurred = blurFloat(gray, p.descriptor_blur_px);
  const landmarks::AttentionParams a = candidateAttention(attention, p);
  a.validate();
  im.edges = landmarks::edgeMap(gray, a);
  im.candidates = landmarks::densityMaxima(landmarks::densityOfEdges(im.edges, a), a);
  return im;
}

void LandmarkMatcher::describe(const cv::Mat& blurred, const Eigen::Vector2d& uv,
                               float* out) const {
  cv::Mat patch;
  cv::getRectSubPix(blurred, cv::Size(2 * half_ + 1, 2 * half_ + 1),
                    cv::Point2f(static_cast<float>(uv.x()), static_cast<float>(uv.y())), patch,
                    CV_32F);
  int k = 0;
  for (int oy : offsets_)
    for (int ox : offsets_) out[k++] = patch.at<float>(half_ + oy, half_ + ox);
  normalise(out, k);
}

void LandmarkMatcher::correlate(const PreparedImage& image, const cv::Rect& r, int t,
                                cv::Mat* score) const {
  // TM_CCOEFF_NORMED computed directly, with the image's float copy and summed-area tables
  // made once per image: OpenCV's matchTemplate converts, integrates and goes through a DFT on
  // every call, several times slower for a 17 x 17 template in a small window.
  const int side = 2 * half_ + 1, n = side * side;
  const int rows = r.height - side + 1, cols = r.width - side + 1;
  score->create(rows, cols, CV_32F);
  const std::vector<float>& z = zero_mean_[t];
  const double tn = norms_[t];
  std::vector<float> acc(static_cast<size_t>(cols) + kMaxBlock);
  const size_t step = image.grayf.step1();
  for (int y = 0; y < rows; ++y) {
    correlateRow(image.grayf.ptr<float>(r.y + y) + r.x, step, z.data(), side, cols, acc.data());
    for (int x = 0; x < cols; ++x) {
      const int gy = r.y + y, gx = r.x + x;
      auto box = [&](const cv::Mat& m) {
        return m.at<double>(gy + side, gx + side) - m.at<double>(gy, gx + side) -
               m.at<double>(gy + side, gx) + m.at<double>(gy, gx);
      };
      const double s1 = box(image.sum), s2 = box(image.sqsum);
      const double var = s2 - s1 * s1 / n;  // n times the window's variance
      score->at<float>(y, x) =
          var > 1e-6 && tn > 1e-6 ? static_cast<float>(acc[x] / (tn * std::sqrt(var))) : 0.0f;
    }
  }
}

std::optional<LandmarkMatch> LandmarkMatcher::refine(const PreparedImage& image, int t,
                                                     const Eigen::Vector2d& uv, int radius) const {
  const cv::Mat& gray = image.gray;
  const int h = half_, side = 2 * h + 1;
  const int cu = static_cast<int>(std::lround(uv.x())), cv_ = static_cast<int>(std::lround(uv.y()));
  const int x0 = std::max(0, cu - h - radius), y0 = std::max(0, cv_ - h - radius);
  const int x1 = std::min(gray.cols, cu + h + radius + 1);
  const int y1 = std::min(gray.rows, cv_ + h + radius + 1);
  if (x1 - x0 < side || y1 - y0 < side) return std::nullopt;
  cv::Mat score;
  correlate(image, cv::Rect(x0, y0, x1 - x0, y1 - y0), t, &score);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  if (!std::isfinite(best)) return std::nullopt;
  const Eigen::Vector2d peak = landmarks::subPixelPeak(score, at);
  LandmarkMatch m;
  m.landmark = owner_[t];
  m.uv = {x0 + h + peak.x(), y0 + h + peak.y()};
  m.correlation = best;
  return m;
}

std::vector<LandmarkMatch> LandmarkMatcher::match(const PreparedImage& image,
                                                  double min_margin) const {
  std::vector<LandmarkMatch> out;
  const int n = static_cast<int>(image.candidates.size());
  if (n == 0 || bank_.rows() == 0) return out;
  const int dim = static_cast<int>(bank_.cols());
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> q(n, dim);
  for (int j = 0; j < n; ++j) describe(image.blurred, image.candidates[j].uv, q.row(j).data());
  const Eigen::MatrixXf s = q * bank_.transpose();  // n x templates, stage-1 correlations

  std::vector<LandmarkMatch> per_landmark(landmark_count_);
  std::vector<std::pair<float, int>> best_row(landmark_count_);  // (score, bank row)
  std::vector<int> order(landmark_count_);
  for (int j = 0; j < n; ++j) {
    for (int l = 0; l < landmark_count_; ++l) {
      best_row[l] = {-2.0f, -1};
      for (int r = first_row_[l]; r < first_row_[l + 1]; ++r)
        if (s(j, r) > best_row[l].first) best_row[l] = {s(j, r), r};
    }
    const int k = std::min(p_.shortlist, landmark_count_);
    for (int l = 0; l < landmark_count_; ++l) order[l] = l;
    std::partial_sort(order.begin(), order.begin() + k, order.end(),
                      [&](int a, int b) { return best_row[a].first > best_row[b].first; });
    // The best refined landmark against the runner-up; an unrefined landmark's stage-1 score
    // is a lower bound of its refined one, so it counts as a rival too.
    double second = k < landmark_count_ ? best_row[order[k]].first : -1.0;
    std::optional<LandmarkMatch> best;
    for (int i = 0; i < k; ++i) {
      const int l = order[i];
      if (best_row[l].first < p_.min_prescore || best_row[l].second < 0) break;
      const auto m = refine(image, best_row[l].second, image.candidates[j].uv, p_.refine_radius_px);
      if (!m) continue;
      if (!best || m->correlation > best->correlation) {
        if (best) second = std::max(second, best->correlation);
        best = m;
      } else {
        second = std::max(second, m->correlation);
      }
    }
    if (!best || best->correlation < p_.min_correlation) continue;
    best->margin = best->correlation - std::max(second, -1.0);
    if (best->margin < min_margin) continue;
    best->candidate = j;
    LandmarkMatch& slot = per_landmark[best->landmark];
    if (slot.landmark < 0 || best->correlation > slot.correlation) slot = *best;
  }
  for (const LandmarkMatch& m : per_landmark)
    if (m.landmark >= 0) out.push_back(m);
  return out;
}

std::optional<LandmarkMatch> LandmarkMatcher::matchNear(const PreparedImage& image, int landmark,
                                                        int template_index,
                                                        const Eigen::Vector2d& predicted,
                                                        int radius) const {
  if (landmark < 0 || landmark >= landmark_count_) {
    throw std::out_of_range("LandmarkMatcher::matchNear: landmark " + std::to_string(landmark));
  }
  const int t = first_row_[landmark] + template_index;
  if (template_index < 0 || t >= first_row_[landmark + 1]) {
    throw std::out_of_range("LandmarkMatcher::matchNear: template " +
                            std::to_string(template_index));
  }
  auto m = refine(image, t, predicted, radius);
  if (!m || m->correlation < p_.min_correlation) return std::nullopt;
  return m;
}

}  // namespace tether::localization
