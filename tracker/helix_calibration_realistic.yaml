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
  - {distance_m: 1.216653, row_px: 52.303132, span_px: 82.098629, sigma_rho_m: 0.004597, sigma_phi_rad: 0.01152, sigma_theta_rad: 0.02839, samples: 24}
  - {distance_m: 1.265319, row_px: 50.046525, span_px: 78.556501, sigma_rho_m: 0.00454, sigma_phi_rad: 0.01077, sigma_theta_rad: 0.02643, samples: 24}
  - {distance_m: 1.315932, row_px: 47.897251, span_px: 75.182852, sigma_rho_m: 0.004582, sigma_phi_rad: 0.009643, sigma_theta_rad: 0.0246, samples: 24}
  - {distance_m: 1.368569, row_px: 45.849369, span_px: 71.968353, sigma_rho_m: 0.005014, sigma_phi_rad: 0.009392, sigma_theta_rad: 0.02407, samples: 24}
  - {distance_m: 1.423312, row_px: 43.897333, span_px: 68.904302, sigma_rho_m: 0.004811, sigma_phi_rad: 0.008406, sigma_theta_rad: 0.02514, samples: 24}
  - {distance_m: 1.480244, row_px: 42.035966, span_px: 65.982572, sigma_rho_m: 0.004736, sigma_phi_rad: 0.007735, sigma_theta_rad: 0.02328, samples: 24}
  - {distance_m: 1.539454, row_px: 40.260428, span_px: 63.195564, sigma_rho_m: 0.004372, sigma_phi_rad: 0.007414, sigma_theta_rad: 0.02366, samples: 24}
  - {distance_m: 1.601032, row_px: 38.56619, span_px: 60.53617, sigma_rho_m: 0.004089, sigma_phi_rad: 0.006469, sigma_theta_rad: 0.02411, samples: 24}
  - {distance_m: 1.665074, row_px: 36.949006, span_px: 57.997727, sigma_rho_m: 0.004083, sigma_phi_rad: 0.006014, sigma_theta_rad: 0.0224, samples: 24}
  - {distance_m: 1.731676, row_px: 35.404899, span_px: 55.573989, sigma_rho_m: 0.004053, sigma_phi_rad: 0.005488, sigma_theta_rad: 0.02314, samples: 24}
  - {distance_m: 1.800944, row_px: 33.930133, span_px: 53.259093, sigma_rho_m: 0.004184, sigma_phi_rad: 0.004903, sigma_theta_rad: 0.02229, samples: 24}
  - {distance_m: 1.872981, row_px: 32.521198, span_px: 51.047531, sigma_rho_m: 0.00445, sigma_phi_rad: 0.004439, sigma_theta_rad: 0.021, samples: 24}
  - {distance_m: 1.9479, row_px: 31.174796, span_px: 48.934124, sigma_rho_m: 0.004426, sigma_phi_rad: 0.004053, sigma_theta_rad: 0.02212, samples: 24}
  - {distance_m: 2.025817, row_px: 29.887821, span_px: 46.914, sigma_rho_m: 0.004473, sigma_phi_rad: 0.003542, sigma_theta_rad: 0.02137, samples: 24}
  - {distance_m: 2.106849, row_px: 28.65735, span_px: 44.982568, sigma_rho_m: 0.004349, sigma_phi_rad: 0.003088, sigma_theta_rad: 0.02115, samples: 24}
  - {distance_m: 2.191123, row_px: 27.480628, span_px: 43.135502, sigma_rho_m: 0.004346, sigma_phi_rad: 0.002872, sigma_theta_rad: 0.02101, samples: 24}
  - {distance_m: 2.278768, row_px: 26.355053, span_px: 41.368722, sigma_rho_m: 0.004682, sigma_phi_rad: 0.002574, sigma_theta_rad: 0.01914, samples: 24}
  - {distance_m: 2.369919, row_px: 25.278174, span_px: 39.678377, sigma_rho_m: 0.004675, sigma_phi_rad: 0.002631, sigma_theta_rad: 0.02009, samples: 24}
  - {distance_m: 2.464716, row_px: 24.247672, span_px: 38.06083, sigma_rho_m: 0.004816, sigma_phi_rad: 0.002488, sigma_theta_rad: 0.01895, samples: 24}
  - {distance_m: 2.563304, row_px: 23.261357, span_px: 36.512641, sigma_rho_m: 0.004652, sigma_phi_rad: 0.002451, sigma_theta_rad: 0.01885, samples: 24}
  - {distance_m: 2.665836, row_px: 22.317157, span_px: 35.03056, sigma_rho_m: 0.004666, sigma_phi_rad: 0.002474, sigma_theta_rad: 0.02053, samples: 24}
  - {distance_m: 2.77247, row_px: 21.413113, span_px: 33.611509, sigma_rho_m: 0.005025, sigma_phi_rad: 0.002438, sigma_theta_rad: 0.01996, samples: 24}
  - {distance_m: 2.883369, row_px: 20.547367, span_px: 32.252574, sigma_rho_m: 0.00535, sigma_phi_rad: 0.002532, sigma_theta_rad: 0.02165, samples: 24}
  - {distance_m: 2.998703, row_px: 19.718161, span_px: 30.950995, sigma_rho_m: 0.005291, sigma_phi_rad: 0.002773, sigma_theta_rad: 0.02264, samples: 24}
  - {distance_m: 3.118651, row_px: 18.923828, span_px: 29.704154, sigma_rho_m: 0.005246, sigma_phi_rad: 0.002904, sigma_theta_rad: 0.02255, samples: 24}
  - {distance_m: 3.243398, row_px: 18.162786, span_px: 28.50957, sigma_rho_m: 0.004994, sigma_phi_rad: 0.002967, sigma_theta_rad: 0.02308, samples: 24}
  - {distance_m: 3.373133, row_px: 17.433535, span_px: 27.364887, sigma_rho_m: 0.005102, sigma_phi_rad: 0.003122, sigma_theta_rad: 0.02567, samples: 24}
  - {distance_m: 3.508059, row_px: 16.734649, span_px: 26.267868, sigma_rho_m: 0.005394, sigma_phi_rad: 0.003193, sigma_theta_rad: 0.02517, samples: 24}
  - {distance_m: 3.648381, row_px: 16.064777, span_px: 25.21639, sigma_rho_m: 0.006564, sigma_phi_rad: 0.003396, sigma_theta_rad: 0.02527, samples: 24}
  - {distance_m: 3.794316, row_px: 15.422631, span_px: 24.208433, sigma_rho_m: 0.007012, sigma_phi_rad: 0.003702, sigma_theta_rad: 0.02396, samples: 24}
  - {distance_m: 3.946089, row_px: 14.806989, span_px: 23.242079, sigma_rho_m: 0.007332, sigma_phi_rad: 0.003984, sigma_theta_rad: 0.02439, samples: 24}
  - {distance_m: 4.103933, row_px: 14.216688, span_px: 22.315501, sigma_rho_m: 0.008018, sigma_phi_rad: 0.004235, sigma_theta_rad: 0.02852, samples: 24}
  - {distance_m: 4.26809, row_px: 13.650622, span_px: 21.426965, sigma_rho_m: 0.007525, sigma_phi_rad: 0.004376, sigma_theta_rad: 0.02951, samples: 24}
  - {distance_m: 4.438813, row_px: 13.107738, span_px: 20.574815, sigma_rho_m: 0.007641, sigma_phi_rad: 0.004483, sigma_theta_rad: 0.02998, samples: 24}
  - {distance_m: 4.616366, row_px: 12.587031, span_px: 19.757479, sigma_rho_m: 0.007835, sigma_phi_rad: 0.004777, sigma_theta_rad: 0.0292, samples: 24}
  - {distance_m: 4.801021, row_px: 12.087548, span_px: 18.973455, sigma_rho_m: 0.007799, sigma_phi_rad: 0.004965, sigma_theta_rad: 0.02549, samples: 24}
  - {distance_m: 4.993061, row_px: 11.608378, span_px: 18.221316, sigma_rho_m: 0.00856, sigma_phi_rad: 0.005088, sigma_theta_rad: 0.02716, samples: 24}
  - {distance_m: 5.192784, row_px: 11.148652, span_px: 17.499698, sigma_rho_m: 0.01439, sigma_phi_rad: 0.005384, sigma_theta_rad: 0.03036, samples: 24}
  - {distance_m: 5.400495, row_px: 10.707543, span_px: 16.807304, sigma_rho_m: 0.01591, sigma_phi_rad: 0.005433, sigma_theta_rad: 0.03043, samples: 24}
  - {distance_m: 5.616515, row_px: 10.284263, span_px: 16.142893, sigma_rho_m: 0.02616, sigma_phi_rad: 0.005552, sigma_theta_rad: 0.04027, samples: 24}
  - {distance_m: 5.841176, row_px: 9.8780569, span_px: 15.505284, sigma_rho_m: 0.02701, sigma_phi_rad: 0.005825, sigma_theta_rad: 0.04397, samples: 24}
  - {distance_m: 6.074823, row_px: 9.4882071, span_px: 14.893349, sigma_rho_m: 0.02524, sigma_phi_rad: 0.005915, sigma_theta_rad: 0.04418, samples: 24}
  - {distance_m: 6.317816, row_px: 9.114027, span_px: 14.30601, sigma_rho_m: 0.02795, sigma_phi_rad: 0.006048, sigma_theta_rad: 0.04583, samples: 24}
  - {distance_m: 6.570528, row_px: 8.7548613, span_px: 13.742238, sigma_rho_m: 0.0224, sigma_phi_rad: 0.00613, sigma_theta_rad: 0.04309, samples: 24}
  - {distance_m: 6.833349, row_px: 8.4100842, span_px: 13.201052, sigma_rho_m: 0.03445, sigma_phi_rad: 0.006161, sigma_theta_rad: 0.04603, samples: 24}
  - {distance_m: 7.106683, row_px: 8.0790974, span_px: 12.681512, sigma_rho_m: 0.03934, sigma_phi_rad: 0.006223, sigma_theta_rad: 0.05401, samples: 24}
  - {distance_m: 7.390951, row_px: 7.7613295, span_px: 12.182722, sigma_rho_m: 0.04173, sigma_phi_rad: 0.006367, sigma_theta_rad: 0.0563, samples: 24}
  - {distance_m: 7.686589, row_px: 7.4562342, span_px: 11.703823, sigma_rho_m: 0.04585, sigma_phi_rad: 0.00644, sigma_theta_rad: 0.05877, samples: 24}
  - {distance_m: 7.994052, row_px: 7.1632892, span_px: 11.243996, sigma_rho_m: 0.04042, sigma_phi_rad: 0.006535, sigma_theta_rad: 0.05879, samples: 23}
