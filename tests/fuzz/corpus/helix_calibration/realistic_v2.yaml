# Helix tracker look-up table: pattern row (and span) in the image vs distance.
# Built by tether-calibrate-helix; see tracker/README.md.
format: tether_helix_calibration
version: 2
camera: {width: 640, height: 480, fx: 554.2562584, fy: 554.2562584, cx: 319.5, cy: 239.5}
lens: {fx: 555.3542767, fy: 555.1735094, cx: 342.8445032, cy: 235.0476676, k1: -0.2676903447, k2: -0.02843760247, p1: 0.002028068268, p2: -0.0004036439472, k3: 0.2125095344, source: "tether-calibrate-camera base_chessboard (9x6 board, 24 of 24 images)"}
mount: {yaw_deg: 0.443403, pitch_deg: -2.47931, roll_deg: 2.55462}
tilt_sigma_deg: 1.171
camera_forward_m: 0.018
camera_height_m: 0.5076466
entries:
  - {distance_m: 1, row_px: 65.437062, span_px: 102.71456, sigma_rho_m: 0.004326, sigma_phi_rad: 0.01441, sigma_theta_rad: 0.03351, samples: 24}
  - {distance_m: 1.04, row_px: 62.537884, span_px: 98.163807, sigma_rho_m: 0.004386, sigma_phi_rad: 0.01353, sigma_theta_rad: 0.03281, samples: 24}
  - {distance_m: 1.0816, row_px: 59.783167, span_px: 93.839811, sigma_rho_m: 0.004576, sigma_phi_rad: 0.01327, sigma_theta_rad: 0.03313, samples: 24}
  - {distance_m: 1.124864, row_px: 57.164338, span_px: 89.729116, sigma_rho_m: 0.004819, sigma_phi_rad: 0.0128, sigma_theta_rad: 0.03313, samples: 24}
  - {distance_m: 1.169859, row_px: 54.673452, span_px: 85.819247, sigma_rho_m: 0.004566, sigma_phi_rad: 0.01167, sigma_theta_rad: 0.03034, samples: 24}
