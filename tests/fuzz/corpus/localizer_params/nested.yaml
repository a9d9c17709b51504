matcher: {min_correlation: 0.8}
acceptance:
  min_log_likelihood_ratio: 15
  min_found_fraction: 0.7
verification: {guided_rounds: 3}
refiners: {ridge_steps: 1}
