// The single-image localizer on rendered images of the simulator's lab (fixture: a small map
// learned from a 9 x 9 grid of poses, 12.5 cm apart, looking north and east).
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "common/angle.h"
#include "landmarks/map_file.h"
#include "tests/localization/test_localization_fixture.h"
#include "tests/numeric_jacobian.h"

using namespace tether::landmarks;
using namespace tether::localization;
using tether::common::kPi;
using tether::common::Pose2;
using tether::testing::labMap;
using tether::testing::renderAt;

namespace {

struct Error {
  double xy = 0.0, theta = 0.0, mahalanobis = 0.0;
};

Error errorOf(const LocalizationResult& r, const Pose2& truth) {
  Error e;
  const Eigen::Vector3d d(r.pose.x - truth.x, r.pose.y - truth.y,
                          tether::common::angleDiff(r.pose.theta, truth.theta));
  e.xy = d.head<2>().norm();
  e.theta = std::abs(d(2));
  e.mahalanobis = std::sqrt(d.dot(r.covariance.inverse() * d));
  return e;
}

// A random pose inside the training grid (5 cm from its edge), heading within 3 degrees of
// the group's.
Pose2 randomPose(std::mt19937_64& rng, double heading) {
  const auto& f = labMap();
  std::uniform_real_distribution<double> ux(f.x_min + 0.05, f.x_max - 0.05),
      uy(f.y_min + 0.05, f.y_max - 0.05), ut(-0.05, 0.05);
  const double x = ux(rng), y = uy(rng);
  return Pose2(x, y, heading + ut(rng));
}

}  // namespace

TEST_CASE("the fast landmark evaluator equals the landmark model", "[localizer][predictor]") {
  const auto& f = labMap();
  REQUIRE(f.map.headings.size() == 2);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(1.4, 2.6), t(-0.2, 0.2);
  for (size_t g = 0; g < f.map.headings.size(); ++g) {
    const HeadingMap& hm = f.map.headings[g];
    for (size_t l = 0; l < hm.landmarks.size(); l += 3) {
      const LandmarkPredictor& fast =
          f.localizer->predictor(static_cast<int>(g), static_cast<int>(l));
      for (int k = 0; k < 5; ++k) {
        const Eigen::Vector3d x(u(rng), u(rng), hm.reference_theta + t(rng));
        Eigen::Matrix<double, 2, 3> J, Jm;
        Eigen::Vector2d uv;
        REQUIRE(fast.predict(x(0), x(1), x(2), &uv, &J));
        const Eigen::Vector2d ref = hm.landmarks[l].predict(x(0), x(1), x(2), &Jm);
        CHECK((uv - ref).norm() < 1e-9);
        CHECK((J - Jm).norm() < 1e-7 * (1.0 + Jm.norm()));
        const Eigen::MatrixXd Jn = tether::testing::numericJacobian(
            [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
              Eigen::Vector2d out;
              fast.predict(p(0), p(1), p(2), &out);
              return out;
            },
            x, 1e-6);
        CHECK((J - Jn).norm() < 1e-4 * (1.0 + Jn.norm()));
        CHECK(std::abs(fast.distanceToSupport(x(0), x(1)) -
                       hm.landmarks[l].distanceToSupport(x(0), x(1))) < 1e-12);
      }
    }
  }
}

TEST_CASE("the robust posterior's gradient matches a numerical derivative",
          "[localizer][posterior]") {
  const auto& f = labMap();
  std::mt19937_64 rng(4);
  const Pose2 truth = randomPose(rng, f.theta);
  const auto matches = f.localizer->matchImage(renderAt(f.world, truth, &rng), 0);
  REQUIRE(matches.size() >= 5);
  std::vector<PoseObservation> obs;
  for (const auto& m : matches) obs.push_back({&f.localizer->predictor(0, m.landmark), m.uv, 0.0});
  // A wrong match too, so the outlier branch of the mixture is exercised.
  obs.push_back({&f.localizer->predictor(0, matches[0].landmark), {40.0, 200.0}, 0.0});
  PosePrior prior;
  prior.mean = Eigen::Vector3d(2.1, 1.9, f.theta + 0.02);
  prior.information = Eigen::Vector3d(100, 50, 300).asDiagonal();
  const PosePosterior post(obs, 0.3, 320.0 * 240.0, 0.7, 0.15, prior);
  for (double extra : {0.0, 3.0}) {
    // Some points near the truth, one far outside the landmarks' support.
    for (const Eigen::Vector3d& x :
         {Eigen::Vector3d(truth.x + 0.01, truth.y - 0.02, truth.theta + 0.01),
          Eigen::Vector3d(truth.x - 0.05, truth.y + 0.03, truth.theta - 0.02),
          Eigen::Vector3d(2.9, 2.8, f.theta + 0.1)}) {
      Eigen::Vector3d g;
      post.logPosterior(x, &g, extra);
      const Eigen::MatrixXd gn = tether::testing::numericJacobian(
          [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
            return Eigen::VectorXd::Constant(1, post.logPosterior(p, nullptr, extra));
          },
          x, 1e-6);
      INFO("extra " << extra << " at " << x.transpose() << ": " << g.transpose() << " vs " << gn);
      CHECK((g - gn.transpose()).norm() < 1e-4 * (1.0 + g.norm()));
    }
  }
  // The wrong match is explained by the outlier term, the others (bottom-up matches at the
  // dense candidates: a few are wrong too) mostly by their models.
  const PosteriorSummary s = post.summarize(truth.vector());
  CHECK(s.responsibility.back() < 0.01);
  CHECK(s.inliers >= static_cast<int>(0.8 * matches.size()));
}

// Errors in the robot's frame. Landmarks on one wall at distance Z ahead make a sideways step
// and a turn look alike (the image shifts by f d_lat / Z and by f d_theta): the "ridge" error
// d_lat + Z d_theta is what one image determines well; d_lat and d_theta alone are weak.
struct FrameError {
  double forward = 0.0, lateral = 0.0, ridge = 0.0;
};

FrameError frameError(const LocalizationResult& r, const Pose2& truth, double wall_distance) {
  const double dx = r.pose.x - truth.x, dy = r.pose.y - truth.y;
  const double c = std::cos(truth.theta), s = std::sin(truth.theta);
  FrameError e;
  e.forward = c * dx + s * dy;
  e.lateral = -s * dx + c * dy;
  e.ridge = e.lateral + wall_distance * tether::common::angleDiff(r.pose.theta, truth.theta);
  return e;
}

TEST_CASE("rendered images at known poses localize", "[localizer]") {
  // Tolerances: the training poses are 12.5 cm apart (the paper's lab error was 17 cm mean
  // with 25 cm); the north wall is 2.5 to 3.5 m ahead, so the well-determined errors (forward,
  // and the sideways-and-turn ridge) must be within 5 cm, while the position error alone may
  // slide along the ridge (bounded at 40 cm, 8 cm on average).
  const auto& f = labMap();
  std::mt19937_64 rng(11);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 12; ++k) {
    const Pose2 truth = randomPose(rng, f.theta);
    const LocalizationResult r = f.localizer->localize(renderAt(f.world, truth, &rng));
    const Error e = errorOf(r, truth);
    const FrameError fe = frameError(r, truth, 5.0 - truth.y);
    INFO("pose " << k << " error " << e.xy * 100 << " cm, " << tether::common::rad2deg(e.theta)
                 << " deg, forward " << fe.forward * 100 << " ridge " << fe.ridge * 100
                 << " cm, matched " << r.landmarks_matched << ", llr " << r.log_likelihood_ratio);
    CHECK(r.accepted);
    CHECK_FALSE(r.featureless);
    CHECK(r.textured_fraction > 0.05);
    CHECK(r.heading_id == 1);
    CHECK(std::abs(fe.forward) < 0.05);
    CHECK(std::abs(fe.ridge) < 0.05);
    CHECK(e.xy < 0.40);
    sum += e.xy;
    ++n;
  }
  CHECK(sum / n < 0.08);
}

TEST_CASE("landmarks expected in view: many inside the mapped area, none far outside it",
          "[localizer]") {
  const auto& f = labMap();
  const int inside = f.localizer->expectedInView(Pose2(2.0, 2.0, f.theta));
  // The guided search at the right pose finds about as many as the map expects there.
  std::mt19937_64 rng(5);
  const LocalizationResult r =
      f.localizer->localize(renderAt(f.world, Pose2(2.0, 2.0, f.theta), &rng));
  REQUIRE(r.accepted);
  CHECK(inside >= 10);
  CHECK(std::abs(inside - r.landmarks_in_view) <= std::max(3, inside / 5));
  // 1.5 m beyond the training poses the models have no support.
  CHECK(f.localizer->expectedInView(Pose2(4.2, 2.0, f.theta)) == 0);
  // An accepted estimate passes every test, the ratio threshold included, and beats every
  // verified pose elsewhere by the ambiguity margin.
  CHECK(r.passes_except_ratio);
  CHECK(r.log_likelihood_ratio >= f.localizer->params().acceptance.min_log_likelihood_ratio);
  CHECK(r.log_likelihood_ratio - r.rival_log_likelihood_ratio >=
        f.localizer->params().acceptance.ambiguity_margin);
}

TEST_CASE("an accepted estimate from the weaker heading group is a correct one", "[localizer]") {
  // The east wall is 3.5 to 4.5 m away: few landmarks (about 9) and few bottom-up matches, so
  // many images are rejected; but an accepted one must be right, and it must have been found
  // among both heading groups without a hint. Depth is seen only through the spread of the
  // landmarks, weak at 4 m: 20 cm forward, 8 cm on the sideways-and-turn ridge.
  const auto& f = labMap();
  std::mt19937_64 rng(12);
  int accepted = 0;
  for (int k = 0; k < 8; ++k) {
    const Pose2 truth = randomPose(rng, f.theta - kPi / 2);  // looking east
    const cv::Mat img = renderAt(f.world, truth, &rng);
    const LocalizationResult r = f.localizer->localize(img);
    const FrameError fe = frameError(r, truth, 6.0 - truth.x);
    INFO("pose " << k << " error " << errorOf(r, truth).xy * 100 << " cm, "
                 << tether::common::rad2deg(errorOf(r, truth).theta) << " deg, forward "
                 << fe.forward * 100 << " ridge " << fe.ridge * 100 << ", llr "
                 << r.log_likelihood_ratio << ", inliers " << r.inliers << " of "
                 << r.landmarks_matched << ", found " << r.landmarks_found << " of "
                 << r.landmarks_in_view << " in view; " << r.reason);
    if (r.accepted) {
      ++accepted;
      CHECK(r.heading_id == 2);
      CHECK(std::abs(fe.forward) < 0.20);
      CHECK(std::abs(fe.ridge) < 0.08);
    }
    // A hint towards the other heading restricts the search to the wrong group: rejected.
    LocalizeOptions wrong;
    wrong.heading_hint = f.theta;
    CHECK_FALSE(f.localizer->localize(img, wrong).accepted);
  }
  WARN("east images accepted: " << accepted << " of 8");
}

TEST_CASE("an image from another world or a blank wall is rejected", "[localizer][reject]") {
  const auto& f = labMap();
  std::mt19937_64 rng(13);
  int rejected = 0, total = 0;
  for (const char* name : {"tiny", "two_rooms"}) {
    const tether::sim::World other = tether::sim::loadWorld(name);
    const auto bounds = other.bounds();
    std::uniform_real_distribution<double> ux(bounds.first.x() + 0.6, bounds.second.x() - 0.6),
        uy(bounds.first.y() + 0.6, bounds.second.y() - 0.6), ut(-kPi, kPi);
    for (int k = 0; k < 6; ++k) {
      Pose2 p(ux(rng), uy(rng), ut(rng));
      if (other.clearance(p.translation()) < 0.4 || other.insideBox(p.translation())) continue;
      const LocalizationResult r = f.localizer->localize(renderAt(other, p, &rng));
      INFO(name << " pose " << k << ": matched " << r.landmarks_matched << " inliers " << r.inliers
                << " llr " << r.log_likelihood_ratio);
      CHECK_FALSE(r.accepted);
      rejected += !r.accepted;
      ++total;
    }
  }
  CHECK(total >= 6);
  // The lab looking west or south: walls the map has never seen.
  for (double heading : {kPi, -kPi / 2}) {
    const LocalizationResult r =
        f.localizer->localize(renderAt(f.world, Pose2(2.0, 2.0, heading), &rng));
    INFO("heading " << heading << ": llr " << r.log_likelihood_ratio);
    CHECK_FALSE(r.accepted);
  }
  // A blank wall filling the view: nothing to match, a rejected estimate with the search
  // space's spread, not a confident pose.
  cv::Mat blank(f.camera.height, f.camera.width, CV_8UC1, cv::Scalar(150));
  cv::Mat noise(blank.size(), CV_8UC1);
  cv::randn(noise, 0, 2);
  blank += noise;
  const LocalizationResult r = f.localizer->localize(blank);
  CHECK_FALSE(r.accepted);
  // Labelled as a blank view, so that a rejection there is not taken for the map's fault.
  CHECK(r.featureless);
  CHECK(r.textured_fraction < 0.005);
  CHECK(r.reason.rfind("featureless view (", 0) == 0);
  CHECK(r.landmarks_matched <= 2);
  CHECK(std::sqrt(r.covariance(0, 0)) > 0.2);
  CHECK(r.pose.x > 1.0);
  CHECK(r.pose.x < 3.0);
}

TEST_CASE("the matcher's correlation is OpenCV's TM_CCOEFF_NORMED", "[localizer][matcher]") {
  const auto& f = labMap();
  std::mt19937_64 rng(16);
  const cv::Mat img = renderAt(f.world, randomPose(rng, f.theta), &rng);
  const HeadingMap& hm = f.map.headings[0];
  const int h = f.map.tracking.patch_half;
  MatcherParams any;
  any.min_correlation = 1e-3;  // every peak is reported
  const LandmarkMatcher matcher(hm, h, any);
  const PreparedImage im = LandmarkMatcher::prepare(img, f.map.attention, MatcherParams{});
  // Radii giving every width of the correlation's register blocks (1 to 33 outputs a row), and
  // windows flush with the image's right edge and its bottom-right corner, where the blocks read
  // into the padding (a build with -fsanitize=address fails here without it).
  for (const int r : {0, 1, 2, 4, 5, 6, 7, 8, 10, 16}) {
    CAPTURE(r);
    std::uniform_real_distribution<double> uu(h + r + 2, img.cols - h - r - 3),
        vv(h + r + 2, img.rows - h - r - 3);
    int compared = 0;
    for (int l = 0; l < static_cast<int>(hm.landmarks.size()) && compared < 12; l += 2) {
      Eigen::Vector2d at(uu(rng), vv(rng));
      if (l % 3 == 0) at.x() = img.cols - 1 - h - r;
      if (l % 6 == 0) at.y() = img.rows - 1 - h - r;  // the bottom-right corner: the last row
      const cv::Rect win(static_cast<int>(std::lround(at.x())) - h - r,
                         static_cast<int>(std::lround(at.y())) - h - r, 2 * (h + r) + 1,
                         2 * (h + r) + 1);
      REQUIRE(win.x + win.width <= img.cols);
      cv::Mat score;
      cv::matchTemplate(img(win), hm.landmarks[l].templates[0].patch, score, cv::TM_CCOEFF_NORMED);
      double best;
      cv::Point p;
      cv::minMaxLoc(score, nullptr, &best, nullptr, &p);
      const auto m = matcher.matchNear(im, l, 0, at, r);
      if (best < 0.05) continue;  // too flat to tell the peak
      REQUIRE(m);
      // Both sum 289 float products: they agree to a few 1e-4 where a window has little contrast.
      CHECK(m->correlation == Approx(best).margin(3e-4));
      CHECK(std::abs(m->uv.x() - (win.x + p.x + h)) <= 0.5);
      CHECK(std::abs(m->uv.y() - (win.y + p.y + h)) <= 0.5);
      ++compared;
    }
    CHECK(compared >= 6);
  }
}

TEST_CASE("an estimate held at a wrong pose by a tight prior is rejected", "[localizer][reject]") {
  // The guided search then finds only chance look-alikes near the predictions, and most of the
  // landmarks expected in view not at all: the evidence is against the pose. At the true pose
  // the same prior gives an accepted estimate.
  const auto& f = labMap();
  std::mt19937_64 rng(17);
  int tried = 0;
  for (int k = 0; k < 4; ++k) {
    const Pose2 truth = randomPose(rng, f.theta);
    const cv::Mat img = renderAt(f.world, truth, &rng);
    for (const Eigen::Vector3d& off :
         {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.3, 0.0, 0.0),
          Eigen::Vector3d(0.0, 0.0, 0.1)}) {
      LocalizeOptions o;
      o.prior = PosePrior{};
      o.prior->mean = truth.vector() + off;
      o.prior->information = Eigen::Vector3d(1e6, 1e6, 1e7).asDiagonal();
      const LocalizationResult r = f.localizer->localize(img, o);
      INFO("pose " << k << " prior off by " << off.transpose() << ": llr " << r.log_likelihood_ratio
                   << ", found " << r.landmarks_found << " of " << r.landmarks_in_view << "; "
                   << r.reason);
      CHECK(r.accepted == off.isZero());
      if (!off.isZero()) {
        CHECK(r.landmarks_found < 0.5 * r.landmarks_in_view);
        CHECK(r.log_likelihood_ratio < 0.0);
      }
    }
    ++tried;
  }
  CHECK(tried == 4);
}

TEST_CASE("a view turned beyond the hint's range is rejected", "[localizer][reject]") {
  // Looking 30 degrees left of the hinted heading: the estimate would have to trade the turn
  // for a sideways step, on the edge of the searched headings.
  const auto& f = labMap();
  std::mt19937_64 rng(18);
  int rejected = 0;
  for (int k = 0; k < 6; ++k) {
    Pose2 p = randomPose(rng, f.theta);
    p = Pose2(p.x, p.y, f.theta + tether::common::deg2rad(30.0));
    LocalizeOptions o;
    o.heading_hint = f.theta;
    const LocalizationResult r = f.localizer->localize(renderAt(f.world, p, &rng), o);
    INFO("pose " << k << ": " << (r.accepted ? "accepted" : r.reason) << ", error "
                 << errorOf(r, p).xy * 100 << " cm");
    CHECK_FALSE(r.accepted);
    rejected += !r.accepted;
  }
  CHECK(rejected == 6);
}

TEST_CASE("30 percent wrong matches do not move the estimate", "[localizer][robust]") {
  // Wrong matches of two kinds: a landmark put where another one was seen (a plausible
  // confusion), and a landmark at a random place. Tolerance: 3 cm from the clean estimate in
  // what one image of a wall determines (forward, and the sideways-and-turn ridge: see the
  // test above), well under the 12.5 cm training spacing; along the ridge, where the clean
  // posterior is nearly flat, 20 cm.
  const auto& f = labMap();
  std::mt19937_64 rng(14);
  const int nl = static_cast<int>(f.map.headings[0].landmarks.size());
  int trials = 0;
  for (int k = 0; k < 6; ++k) {
    const Pose2 truth = randomPose(rng, f.theta);
    // The good matches: bottom-up matches within 3 px of their landmark's prediction at the
    // true pose (bottom-up matching at dense candidates also yields wrong ones).
    std::vector<LandmarkMatch> matches;
    for (const auto& m : f.localizer->matchImage(renderAt(f.world, truth, &rng), 0)) {
      Eigen::Vector2d uv;
      if (f.localizer->predictor(0, m.landmark).predict(truth.x, truth.y, truth.theta, &uv) &&
          (uv - m.uv).norm() < 3.0)
        matches.push_back(m);
    }
    if (matches.size() < 6) continue;
    ++trials;
    const LocalizationResult clean = f.localizer->localizeMatches({ViewMatches{0, 0.0, matches}});
    REQUIRE(clean.accepted);
    const int good = static_cast<int>(matches.size());
    const int wrong = static_cast<int>(std::ceil(0.3 * good / 0.7));
    std::uniform_int_distribution<int> pick(0, good - 1), lm(0, nl - 1);
    std::uniform_real_distribution<double> uu(20, 300), vv(20, 220);
    for (int w = 0; w < wrong; ++w) {
      LandmarkMatch m;
      m.landmark = lm(rng);
      m.uv = w % 2 ? Eigen::Vector2d(uu(rng), vv(rng)) : matches[pick(rng)].uv;
      matches.push_back(m);
    }
    const LocalizationResult dirty = f.localizer->localizeMatches({ViewMatches{0, 0.0, matches}});
    const double moved = std::hypot(dirty.pose.x - clean.pose.x, dirty.pose.y - clean.pose.y);
    const Pose2 ref = clean.pose;
    const FrameError fe = frameError(dirty, ref, 5.0 - ref.y);
    INFO("trial " << k << ": " << good << " good + " << wrong << " wrong, moved " << moved * 100
                  << " cm (forward " << fe.forward * 100 << ", ridge " << fe.ridge * 100
                  << "), inliers " << dirty.inliers << "; clean " << errorOf(clean, truth).xy * 100
                  << " cm from the truth");
    CHECK(std::abs(fe.forward) < 0.03);
    CHECK(std::abs(fe.ridge) < 0.03);
    CHECK(moved < 0.20);
    CHECK(dirty.accepted);
    CHECK(dirty.inliers <= good + 1);
  }
  CHECK(trials >= 4);
}

TEST_CASE("a prior is combined with the image", "[localizer][prior]") {
  const auto& f = labMap();
  std::mt19937_64 rng(15);
  const Pose2 truth = randomPose(rng, f.theta);
  const cv::Mat img = renderAt(f.world, truth, &rng);
  const LocalizationResult alone = f.localizer->localize(img);
  LocalizeOptions o;
  o.prior = PosePrior{};
  o.prior->mean = truth.vector() + Eigen::Vector3d(0.03, -0.02, 0.01);
  o.prior->information =
      Eigen::Vector3d(1 / 0.05 / 0.05, 1 / 0.05 / 0.05, 1 / 0.03 / 0.03).asDiagonal();
  const LocalizationResult with = f.localizer->localize(img, o);
  REQUIRE(alone.accepted);
  REQUIRE(with.accepted);
  CHECK(with.covariance.trace() < alone.covariance.trace());
  CHECK(errorOf(with, truth).xy < 0.08);
  // Information adds: the posterior's is the image's plus the prior's (Gauss-Newton).
  CHECK(with.covariance(0, 0) < 0.05 * 0.05);
}

TEST_CASE("images and maps that do not fit give clear errors", "[localizer][errors]") {
  const auto& f = labMap();
  const MapLocalizer& loc = *f.localizer;
  auto message = [&](const cv::Mat& img) {
    try {
      loc.localize(img);
    } catch (const LocalizerInputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0))),
             Catch::Contains("640x480") && Catch::Contains("320x240"));
  CHECK_THAT(message(cv::Mat()), Catch::Contains("empty"));
  CHECK_THAT(message(cv::Mat(240, 320, CV_8UC3, cv::Scalar(0))), Catch::Contains("8-bit grey"));
  LocalizeOptions bad;
  bad.heading_hint = std::nan("");
  CHECK_THROWS_AS(loc.localize(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), bad),
                  LocalizerInputError);
  CHECK_THROWS_AS(loc.localizeMatches({ViewMatches{5, 0.0, {}}}), LocalizerInputError);
  CHECK_THROWS_AS(MapLocalizer(LandmarkMap{}), std::invalid_argument);
  LocalizerParams wrong_params;
  wrong_params.acceptance.ambiguity_distance_m = 0.0;
  CHECK_THROWS_WITH(MapLocalizer(f.map, wrong_params), Catch::Contains("ambiguity_distance_m"));

  // A map file of another format version is refused by the loader, naming the version.
  const std::string file = std::string(TETHER_BINARY_DIR) + "/test_localization_v3.tlm";
  saveMap(f.map, file);
  {
    std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(20);  // after the 20-byte magic line: u32 version
    const char v3[4] = {3, 0, 0, 0};
    io.write(v3, 4);
  }
  try {
    loadMap(file);
    FAIL("a version 3 map loaded");
  } catch (const MapFileError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("version"));
  }
  std::remove(file.c_str());
}

TEST_CASE("a start pose is verified: found from near it when bottom-up matching fails",
          "[localizer][start]") {
  const auto& f = labMap();
  // No bottom-up match at all (no stage-1 correlation reaches 1): only a start can place a view.
  LocalizerParams blind_params;
  blind_params.matcher.min_prescore = 1.0;
  const MapLocalizer blind(f.map, blind_params);
  LocalizerParams ignoring_params = blind_params;
  ignoring_params.verification.verify_start = false;
  const MapLocalizer ignoring(f.map, ignoring_params);
  std::mt19937_64 rng(21);
  for (int k = 0; k < 4; ++k) {
    const Pose2 truth = randomPose(rng, f.theta);
    const cv::Mat img = renderAt(f.world, truth, &rng);
    LocalizeOptions o;
    o.heading_hint = f.theta;
    const LocalizationResult alone = blind.localize(img, o);
    INFO("pose " << k << ": " << alone.reason);
    CHECK_FALSE(alone.accepted);
    CHECK(alone.landmarks_matched == 0);
    // A start 5 cm and 1 degree off (a filter's estimate): the guided search finds the place.
    o.start = Pose2(truth.x + 0.04, truth.y - 0.03, truth.theta + 0.017);
    const LocalizationResult near = blind.localize(img, o);
    INFO("from near: " << near.reason << ", found " << near.landmarks_found << " of "
                       << near.landmarks_in_view);
    CHECK(near.accepted);
    CHECK(errorOf(near, truth).xy < 0.03);
    // Ignored when verify_start is off.
    CHECK_FALSE(ignoring.localize(img, o).accepted);
    // A start 60 cm off, with the search's own optima to compete: no wrong fix. (Without them,
    // the start's optimum on the sideways-and-turn ridge of a single view can pass every test:
    // the start is a start, the search stays on.)
    o.start = Pose2(truth.x + 0.6, truth.y, truth.theta);
    const LocalizationResult far = f.localizer->localize(img, o);
    INFO("from far: " << far.reason << " found " << far.landmarks_found << " of "
                      << far.landmarks_in_view);
    if (far.accepted) CHECK(errorOf(far, truth).xy < 0.05);
  }
  // With bottom-up matches, a good start changes nothing of a right estimate.
  const Pose2 truth(2.0, 2.1, f.theta + 0.01);
  const cv::Mat img = renderAt(f.world, truth, &rng);
  LocalizeOptions o;
  o.heading_hint = f.theta;
  const LocalizationResult plain = f.localizer->localize(img, o);
  o.start = Pose2(truth.x - 0.03, truth.y + 0.03, truth.theta);
  const LocalizationResult started = f.localizer->localize(img, o);
  REQUIRE(plain.accepted);
  REQUIRE(started.accepted);
  CHECK((started.pose.translation() - plain.pose.translation()).norm() < 0.01);
  CHECK(started.hypotheses == plain.hypotheses + 1);
}
