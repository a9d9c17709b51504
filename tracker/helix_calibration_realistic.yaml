# Helix tracker look-up table: pattern row (and span) in the image vs distance.
# Built by tether-calibrate-helix; see tracker/README.md.
format: tether_helix_calibration
version: 2
camera: {width: 640, height: 480, fx: 554.2562584, fy: 554.2562584, cx: 319.5, cy: 239.5}
lens: {fx: 555.3542767, fy: 555.1735094, cx: 342.8445032, cy: 235.0476676, k1: -0.2676903447, k2: -0.02843760247, p1: 0.002028068268, p2: -0.0004036439472, k3: 0.2125095344, source: "tether-calibrate-camera base_chessboard (9x6 board, 24 of 24 images)"}
mount: {yaw_deg: 0.440842, pitch_deg: -2.47574, roll_deg: 2.54987}
tilt_sigma_deg: 1.1699
camera_forward_m: 0.02
camera_height_m: 0.5073982
entries:
  - {distance_m: 1, row_px: 65.295037, span_px: 102.74195, sigma_rho_m: 0.004817, sigma_phi_rad: 0.01436, sigma_theta_rad: 0.02551, samples: 24}
  - {distance_m: 1.04, row_px: 62.398463, span_px: 98.184186, sigma_rho_m: 0.004575, sigma_phi_rad: 0.01452, sigma_theta_rad: 0.02457, samples: 24}
  - {distance_m: 1.0816, row_px: 59.646771, span_px: 93.85439, sigma_rho_m: 0.004792, sigma_phi_rad: 0.01386, sigma_theta_rad: 0.02385, samples: 24}
  - {distance_m: 1.124864, row_px: 57.031317, span_px: 89.738965, sigma_rho_m: 0.004742, sigma_phi_rad: 0.01314, sigma_theta_rad: 0.0241, samples: 24}
  - {distance_m: 1.169859, row_px: 54.544091, span_px: 85.825306, sigma_rho_m: 0.004687, sigma_phi_rad: 0.01215, sigma_theta_rad: 0.02162, samples: 24}
  - {distance_m: 1.216653, row_px: 52.177662, span_px: 82.101723, sigma_rho_m: 0.005006, sigma_phi_rad: 0.01113, sigma_theta_rad: 0.02285, samples: 24}
  - {distance_m: 1.265319, row_px: 49.925129, span_px: 78.557355, sigma_rho_m: 0.004763, sigma_phi_rad: 0.01037, sigma_theta_rad: 0.02184, samples: 24}
  - {distance_m: 1.315932, row_px: 47.780071, span_px: 75.182098, sigma_rho_m: 0.004983, sigma_phi_rad: 0.009664, sigma_theta_rad: 0.02682, samples: 24}
  - {distance_m: 1.368569, row_px: 45.736509, span_px: 71.966546, sigma_rho_m: 0.005055, sigma_phi_rad: 0.008882, sigma_theta_rad: 0.02615, samples: 24}
  - {distance_m: 1.423312, row_px: 43.788867, span_px: 68.901926, sigma_rho_m: 0.005369, sigma_phi_rad: 0.007753, sigma_theta_rad: 0.02921, samples: 24}
  - {distance_m: 1.480244, row_px: 41.931941, span_px: 65.980048, sigma_rho_m: 0.006139, sigma_phi_rad: 0.007469, sigma_theta_rad: 0.02932, samples: 24}
  - {distance_m: 1.539454, row_px: 40.160868, span_px: 63.193258, sigma_rho_m: 0.006093, sigma_phi_rad: 0.006598, sigma_theta_rad: 0.02616, samples: 24}
  - {distance_m: 1.601032, row_px: 38.471098, span_px: 60.534399, sigma_rho_m: 0.007595, sigma_phi_rad: 0.00651, sigma_theta_rad: 0.03045, samples: 24}
  - {distance_m: 1.665074, row_px: 36.858369, span_px: 57.996764, sigma_rho_m: 0.007809, sigma_phi_rad: 0.006037, sigma_theta_rad: 0.02628, samples: 24}
  - {distance_m: 1.731676, row_px: 35.318687, span_px: 55.574069, sigma_rho_m: 0.007426, sigma_phi_rad: 0.005193, sigma_theta_rad: 0.027, samples: 24}
  - {distance_m: 1.800944, row_px: 33.848304, span_px: 53.260417, sigma_rho_m: 0.007819, sigma_phi_rad: 0.005038, sigma_theta_rad: 0.02485, samples: 24}
  - {distance_m: 1.872981, row_px: 32.443701, span_px: 51.050269, sigma_rho_m: 0.007724, sigma_phi_rad: 0.004377, sigma_theta_rad: 0.02468, samples: 24}
  - {distance_m: 1.9479, row_px: 31.101569, span_px: 48.93842, sigma_rho_m: 0.007994, sigma_phi_rad: 0.003933, sigma_theta_rad: 0.02879, samples: 24}
  - {distance_m: 2.025817, row_px: 29.818796, span_px: 46.919973, sigma_rho_m: 0.0096, sigma_phi_rad: 0.003811, sigma_theta_rad: 0.02994, samples: 24}
  - {distance_m: 2.106849, row_px: 28.592451, span_px: 44.990316, sigma_rho_m: 0.01, sigma_phi_rad: 0.003217, sigma_theta_rad: 0.03122, samples: 24}
  - {distance_m: 2.191123, row_px: 27.419775, span_px: 43.145106, sigma_rho_m: 0.009864, sigma_phi_rad: 0.002989, sigma_theta_rad: 0.0303, samples: 24}
  - {distance_m: 2.278768, row_px: 26.298162, span_px: 41.380244, sigma_rho_m: 0.01197, sigma_phi_rad: 0.002808, sigma_theta_rad: 0.03579, samples: 24}
  - {distance_m: 2.369919, row_px: 25.225157, span_px: 39.691867, sigma_rho_m: 0.0143, sigma_phi_rad: 0.002563, sigma_theta_rad: 0.03994, samples: 24}
  - {distance_m: 2.464716, row_px: 24.198438, span_px: 38.076322, sigma_rho_m: 0.0154, sigma_phi_rad: 0.002464, sigma_theta_rad: 0.04468, samples: 24}
  - {distance_m: 2.563304, row_px: 23.215815, span_px: 36.530161, sigma_rho_m: 0.01525, sigma_phi_rad: 0.002402, sigma_theta_rad: 0.04398, samples: 24}
  - {distance_m: 2.665836, row_px: 22.275214, span_px: 35.050122, sigma_rho_m: 0.0141, sigma_phi_rad: 0.002378, sigma_theta_rad: 0.04016, samples: 24}
  - {distance_m: 2.77247, row_px: 21.374674, span_px: 33.633119, sigma_rho_m: 0.0193, sigma_phi_rad: 0.002302, sigma_theta_rad: 0.04784, samples: 24}
  - {distance_m: 2.883369, row_px: 20.512338, span_px: 32.276231, sigma_rho_m: 0.021, sigma_phi_rad: 0.002446, sigma_theta_rad: 0.04825, samples: 24}
  - {distance_m: 2.998703, row_px: 19.686448, span_px: 30.97669, sigma_rho_m: 0.02151, sigma_phi_rad: 0.002502, sigma_theta_rad: 0.04831, samples: 24}
  - {distance_m: 3.118651, row_px: 18.895336, span_px: 29.731873, sigma_rho_m: 0.02405, sigma_phi_rad: 0.002328, sigma_theta_rad: 0.04991, samples: 24}
  - {distance_m: 3.243398, row_px: 18.137422, span_px: 28.539294, sigma_rho_m: 0.02144, sigma_phi_rad: 0.002583, sigma_theta_rad: 0.04094, samples: 24}
  - {distance_m: 3.373133, row_px: 17.411207, span_px: 27.396592, sigma_rho_m: 0.03269, sigma_phi_rad: 0.002682, sigma_theta_rad: 0.06181, samples: 24}
  - {distance_m: 3.508059, row_px: 16.715267, span_px: 26.301527, sigma_rho_m: 0.0347, sigma_phi_rad: 0.003099, sigma_theta_rad: 0.06574, samples: 24}
  - {distance_m: 3.648381, row_px: 16.048249, span_px: 25.251972, sigma_rho_m: 0.0468, sigma_phi_rad: 0.003485, sigma_theta_rad: 0.08243, samples: 24}
  - {distance_m: 3.794316, row_px: 15.408869, span_px: 24.245907, sigma_rho_m: 0.0462, sigma_phi_rad: 0.003702, sigma_theta_rad: 0.08142, samples: 24}
  - {distance_m: 3.946089, row_px: 14.795907, span_px: 23.281408, sigma_rho_m: 0.04444, sigma_phi_rad: 0.004076, sigma_theta_rad: 0.06772, samples: 24}
  - {distance_m: 4.103933, row_px: 14.208201, span_px: 22.35665, sigma_rho_m: 0.04776, sigma_phi_rad: 0.004207, sigma_theta_rad: 0.06804, samples: 24}
  - {distance_m: 4.26809, row_px: 13.644645, span_px: 21.469894, sigma_rho_m: 0.04266, sigma_phi_rad: 0.004332, sigma_theta_rad: 0.05482, samples: 24}
  - {distance_m: 4.438813, row_px: 13.10419, span_px: 20.619486, sigma_rho_m: 0.05791, sigma_phi_rad: 0.004454, sigma_theta_rad: 0.07924, samples: 24}
  - {distance_m: 4.616366, row_px: 12.585833, span_px: 19.80385, sigma_rho_m: 0.05943, sigma_phi_rad: 0.004601, sigma_theta_rad: 0.08083, samples: 24}
  - {distance_m: 4.801021, row_px: 12.088622, span_px: 19.021486, sigma_rho_m: 0.06028, sigma_phi_rad: 0.00474, sigma_theta_rad: 0.08206, samples: 24}
  - {distance_m: 4.993061, row_px: 11.611647, span_px: 18.270964, sigma_rho_m: 0.06277, sigma_phi_rad: 0.005069, sigma_theta_rad: 0.08124, samples: 24}
  - {distance_m: 5.192784, row_px: 11.154043, span_px: 17.550923, sigma_rho_m: 0.09534, sigma_phi_rad: 0.005325, sigma_theta_rad: 0.1028, samples: 24}
  - {distance_m: 5.400495, row_px: 10.714985, span_px: 16.860063, sigma_rho_m: 0.09225, sigma_phi_rad: 0.005501, sigma_theta_rad: 0.1025, samples: 24}
  - {distance_m: 5.616515, row_px: 10.293684, span_px: 16.197146, sigma_rho_m: 0.1025, sigma_phi_rad: 0.005643, sigma_theta_rad: 0.1127, samples: 24}
  - {distance_m: 5.841176, row_px: 9.8893902, span_px: 15.560988, sigma_rho_m: 0.1175, sigma_phi_rad: 0.005711, sigma_theta_rad: 0.1287, samples: 22}
