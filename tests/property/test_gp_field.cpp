#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "property/gp_field.h"

using namespace tether::property;

namespace {

// A known field of the kind the simulator makes: a plane and two Gaussian bumps.
double truth(const Eigen::Vector2d& p) {
  return 0.5 + 0.2 * p.x() + 1.2 * std::exp(-(p - Eigen::Vector2d(0.8, 0.7)).squaredNorm() / 0.32) +
         0.6 * std::exp(-(p - Eigen::Vector2d(1.7, 1.3)).squaredNorm() / 0.18);
}

// Readings on a 0.2 m lattice over 2.4 m x 2 m, with sensor noise, taken at positions off the
// stated ones by N(0, pose_sd) on each axis (the stated covariance says so).
std::vector<FieldSample> readings(double noise, double pose_sd, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<FieldSample> out;
  for (double x = 0.1; x < 2.4; x += 0.2) {
    for (double y = 0.1; y < 2.0; y += 0.2) {
      FieldSample s;
      s.position = {x, y};
      const Eigen::Vector2d actual = s.position + pose_sd * Eigen::Vector2d(n01(rng), n01(rng));
      s.position_cov = pose_sd * pose_sd * Eigen::Matrix2d::Identity();
      s.sigma = noise;
      s.value = truth(actual) + noise * n01(rng);
      out.push_back(s);
    }
  }
  return out;
}

struct Score {
  double rmse = 0, mean_sd = 0, coverage = 0;
};

// Held-out points drawn uniformly inside the sampled area (not on the lattice).
Score score(const GpField& gp, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.1, 2.3), uy(0.1, 1.9);
  const int n = 600;
  Score s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const GpPrediction g = gp.predict(p);
    const double e = g.mean - truth(p);
    s.rmse += e * e;
    s.mean_sd += g.sd;
    if (std::abs(e) <= 1.96 * g.sd) s.coverage += 1;
  }
  s.rmse = std::sqrt(s.rmse / n);
  s.mean_sd /= n;
  s.coverage /= n;
  return s;
}

}  // namespace

TEST_CASE("the GP recovers a known field within its stated error", "[property][gp]") {
  double coverage = 0.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    INFO("seed " << seed);
    const GpField gp = GpField::fit(readings(0.03, 0.0, seed));
    const Score s = score(gp, 100 + seed);
    INFO("rmse " << s.rmse << " mean sd " << s.mean_sd << " coverage " << s.coverage
                 << " length scale " << gp.hyper().length_scale);
    // The field spans 0.5 to 2.2; the sensor's noise is 0.03.
    CHECK(s.rmse < 0.03);
    // The stated error is the error: the RMSE within a factor 1.6 of the mean sd, and the 95 %
    // band holding at least 80 % of held-out truth in each run (held-out points near each other
    // err together: 600 of them are worth far fewer), 88 % on average over the runs.
    CHECK(s.rmse / s.mean_sd > 1 / 1.6);
    CHECK(s.rmse / s.mean_sd < 1.6);
    CHECK(s.coverage > 0.80);
    coverage += s.coverage / 3;
  }
  CHECK(coverage > 0.88);
}

TEST_CASE("input noise: uncertain positions widen the band and keep it honest", "[property][gp]") {
  const auto exact = readings(0.03, 0.0, 7);
  const auto noisy = readings(0.03, 0.06, 7);
  const GpField a = GpField::fit(exact), b = GpField::fit(noisy);
  const Score sa = score(a, 11), sb = score(b, 11);
  INFO("exact: rmse " << sa.rmse << " sd " << sa.mean_sd << "; 6 cm: rmse " << sb.rmse << " sd "
                      << sb.mean_sd << " coverage " << sb.coverage);
  CHECK(sb.mean_sd > 1.3 * sa.mean_sd);
  CHECK(sb.coverage > 0.85);
  // The same readings with their position uncertainty ignored: a narrower band, less honest.
  GpOptions ignore;
  ignore.input_noise = false;
  const Score sc = score(GpField::fit(noisy, ignore), 11);
  INFO("ignored: rmse " << sc.rmse << " sd " << sc.mean_sd << " coverage " << sc.coverage);
  CHECK(sc.mean_sd < sb.mean_sd);
  CHECK(sc.coverage < sb.coverage);
  // With the hyper-parameters held, only the stated covariance differs: the band is wider at
  // every held-out point where the field slopes.
  auto stated = exact;
  for (auto& s : stated) s.position_cov = 0.05 * 0.05 * Eigen::Matrix2d::Identity();
  const GpField held = GpField::fitWith(exact, a.hyper()),
                wide = GpField::fitWith(stated, a.hyper());
  CHECK(score(wide, 5).mean_sd > 1.2 * score(held, 5).mean_sd);
}

TEST_CASE("the GP's gradient is its mean's", "[property][gp]") {
  const GpField gp = GpField::fit(readings(0.03, 0.0, 4));
  const Eigen::Vector2d p(1.1, 0.9);
  const double h = 1e-5;
  const Eigen::Vector2d num(
      (gp.predict(p + Eigen::Vector2d(h, 0)).mean - gp.predict(p - Eigen::Vector2d(h, 0)).mean) /
          (2 * h),
      (gp.predict(p + Eigen::Vector2d(0, h)).mean - gp.predict(p - Eigen::Vector2d(0, h)).mean) /
          (2 * h));
  CHECK((gp.predict(p).gradient - num).norm() < 1e-5);
  CHECK_THROWS_AS(GpField::fit({FieldSample{}, FieldSample{}}), std::invalid_argument);
}
