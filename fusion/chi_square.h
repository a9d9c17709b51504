#pragma once
// Chi-square distribution helpers for gating and consistency (NEES) checks.

namespace tether::fusion {

// Regularised lower incomplete gamma P(a, x), a > 0, x >= 0.
double regularizedGammaP(double a, double x);

// Chi-square CDF with `dof` degrees of freedom (dof may be large, e.g. N runs x 3).
double chiSquareCdf(double x, double dof);

// The x with chiSquareCdf(x, dof) = p, 0 < p < 1 (bisection, relative accuracy ~1e-10).
double chiSquareQuantile(double p, double dof);

}  // namespace tether::fusion
