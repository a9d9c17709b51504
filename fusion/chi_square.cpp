#include "fusion/chi_square.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::fusion {

double regularizedGammaP(double a, double x) {
  if (!(a > 0.0) || x < 0.0) {
    throw std::invalid_argument("regularizedGammaP: need a > 0 and x >= 0, got a=" +
                                std::to_string(a) + " x=" + std::to_string(x));
  }
  if (x == 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Series: P = x^a e^-x / Gamma(a+1) * sum x^n / ((a+1)...(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-15) break;
    }
    return std::exp(log_prefix) * sum;
  }
  // Continued fraction for Q = 1 - P (modified Lentz).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

double chiSquareCdf(double x, double dof) {
  if (x <= 0.0) return 0.0;
  return regularizedGammaP(0.5 * dof, 0.5 * x);
}

double chiSquareQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0)) {
    throw std::invalid_argument("chiSquareQuantile: need 0 < p < 1 and dof > 0, got p=" +
                                std::to_string(p) + " dof=" + std::to_string(dof));
  }
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
  while (chiSquareCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chiSquareCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace tether::fusion

#include "fusion/consistency.h"

namespace tether::fusion {

std::pair<double, double> averageNeesBounds(int dim, int runs, double confidence) {
  const double dof = double(dim) * runs;
  const double a = 0.5 * (1.0 - confidence);
  return {chiSquareQuantile(a, dof) / runs, chiSquareQuantile(1.0 - a, dof) / runs};
}

}  // namespace tether::fusion
