# Helix tracker look-up table: pattern row (and span) in the image vs distance.
# Built by tether-calibrate-helix; see tracker/README.md.
format: tether_helix_calibration
version: 1
camera: {width: 640, height: 480, fx: 554.2562584, fy: 554.2562584, cx: 319.5, cy: 239.5}
camera_height_m: 0.4999996
entries:
  - {distance_m: 1, row_px: 59.07434, span_px: 100.21856, sigma_rho_m: 0.000282, sigma_phi_rad: 0.0003665, sigma_theta_rad: 0.003217, samples: 24}
  - {distance_m: 1.04, row_px: 56.497693, span_px: 95.898769, sigma_rho_m: 0.0002452, sigma_phi_rad: 0.0003455, sigma_theta_rad: 0.003098, samples: 24}
  - {distance_m: 1.0816, row_px: 54.079104, span_px: 91.762986, sigma_rho_m: 0.0003122, sigma_phi_rad: 0.000355, sigma_theta_rad: 0.00349, samples: 24}
  - {distance_m: 1.124864, row_px: 51.754186, span_px: 87.861752, sigma_rho_m: 0.0003149, sigma_phi_rad: 0.0003599, sigma_theta_rad: 0.003651, samples: 24}
