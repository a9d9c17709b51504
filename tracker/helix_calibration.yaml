# Helix tracker look-up table: pattern row (and span) in the image vs distance.
# Built by tether-calibrate-helix; see tracker/README.md.
format: tether_helix_calibration
version: 1
camera: {width: 640, height: 480, fx: 554.2562584, fy: 554.2562584, cx: 319.5, cy: 239.5}
camera_height_m: 0.5000346
entries:
  - {distance_m: 1, row_px: 59.099255, span_px: 100.13016, sigma_rho_m: 0.0006941, sigma_phi_rad: 0.0003665, sigma_theta_rad: 0.004604, samples: 24}
  - {distance_m: 1.04, row_px: 56.470114, span_px: 95.881269, sigma_rho_m: 0.0006443, sigma_phi_rad: 0.0003455, sigma_theta_rad: 0.004549, samples: 24}
  - {distance_m: 1.0816, row_px: 54.099942, span_px: 91.704165, sigma_rho_m: 0.0006979, sigma_phi_rad: 0.000355, sigma_theta_rad: 0.004498, samples: 24}
  - {distance_m: 1.124864, row_px: 51.738151, span_px: 87.901259, sigma_rho_m: 0.0007547, sigma_phi_rad: 0.0003599, sigma_theta_rad: 0.004602, samples: 24}
  - {distance_m: 1.169859, row_px: 49.571432, span_px: 83.954337, sigma_rho_m: 0.001212, sigma_phi_rad: 0.0003595, sigma_theta_rad: 0.005253, samples: 24}
  - {distance_m: 1.216653, row_px: 47.381895, span_px: 80.721138, sigma_rho_m: 0.001384, sigma_phi_rad: 0.0003806, sigma_theta_rad: 0.005371, samples: 24}
  - {distance_m: 1.265319, row_px: 45.456529, span_px: 77.003814, sigma_rho_m: 0.001954, sigma_phi_rad: 0.0003666, sigma_theta_rad: 0.007105, samples: 24}
  - {distance_m: 1.315932, row_px: 43.500805, span_px: 73.914727, sigma_rho_m: 0.002128, sigma_phi_rad: 0.0003599, sigma_theta_rad: 0.007755, samples: 24}
  - {distance_m: 1.368569, row_px: 41.759055, span_px: 70.638855, sigma_rho_m: 0.001945, sigma_phi_rad: 0.0003754, sigma_theta_rad: 0.007664, samples: 24}
  - {distance_m: 1.423312, row_px: 39.970292, span_px: 67.732655, sigma_rho_m: 0.002244, sigma_phi_rad: 0.0003627, sigma_theta_rad: 0.008631, samples: 24}
  - {distance_m: 1.480244, row_px: 38.232143, span_px: 65.126115, sigma_rho_m: 0.001819, sigma_phi_rad: 0.0003775, sigma_theta_rad: 0.007513, samples: 24}
  - {distance_m: 1.539454, row_px: 36.746813, span_px: 62.129421, sigma_rho_m: 0.002128, sigma_phi_rad: 0.0003617, sigma_theta_rad: 0.007591, samples: 24}
  - {distance_m: 1.601032, row_px: 35.18254, span_px: 59.620197, sigma_rho_m: 0.003644, sigma_phi_rad: 0.0003517, sigma_theta_rad: 0.01081, samples: 24}
  - {distance_m: 1.665074, row_px: 33.733554, span_px: 57.443184, sigma_rho_m: 0.003831, sigma_phi_rad: 0.000351, sigma_theta_rad: 0.01122, samples: 24}
  - {distance_m: 1.731676, row_px: 32.434193, span_px: 54.700354, sigma_rho_m: 0.004393, sigma_phi_rad: 0.0003357, sigma_theta_rad: 0.01247, samples: 24}
  - {distance_m: 1.800944, row_px: 31.01091, span_px: 52.441981, sigma_rho_m: 0.004415, sigma_phi_rad: 0.000354, sigma_theta_rad: 0.01259, samples: 24}
  - {distance_m: 1.872981, row_px: 29.679117, span_px: 50.51156, sigma_rho_m: 0.00563, sigma_phi_rad: 0.0003382, sigma_theta_rad: 0.01393, samples: 24}
  - {distance_m: 1.9479, row_px: 28.414441, span_px: 48.56137, sigma_rho_m: 0.005738, sigma_phi_rad: 0.0003332, sigma_theta_rad: 0.01412, samples: 24}
  - {distance_m: 2.025817, row_px: 27.39622, span_px: 46.215711, sigma_rho_m: 0.006239, sigma_phi_rad: 0.0003531, sigma_theta_rad: 0.01467, samples: 24}
  - {distance_m: 2.106849, row_px: 26.260419, span_px: 44.349143, sigma_rho_m: 0.006551, sigma_phi_rad: 0.000367, sigma_theta_rad: 0.01523, samples: 24}
  - {distance_m: 2.191123, row_px: 25.120762, span_px: 42.836848, sigma_rho_m: 0.006155, sigma_phi_rad: 0.0003623, sigma_theta_rad: 0.01306, samples: 24}
  - {distance_m: 2.278768, row_px: 24.075979, span_px: 41.13301, sigma_rho_m: 0.008472, sigma_phi_rad: 0.0003444, sigma_theta_rad: 0.01552, samples: 24}
  - {distance_m: 2.369919, row_px: 23.214928, span_px: 39.121888, sigma_rho_m: 0.008832, sigma_phi_rad: 0.0003536, sigma_theta_rad: 0.01729, samples: 24}
  - {distance_m: 2.464716, row_px: 22.246717, span_px: 37.765662, sigma_rho_m: 0.01015, sigma_phi_rad: 0.0003256, sigma_theta_rad: 0.01873, samples: 24}
  - {distance_m: 2.563304, row_px: 21.425954, span_px: 35.968925, sigma_rho_m: 0.01017, sigma_phi_rad: 0.0003514, sigma_theta_rad: 0.0194, samples: 24}
  - {distance_m: 2.665836, row_px: 20.425774, span_px: 34.885909, sigma_rho_m: 0.00845, sigma_phi_rad: 0.0003676, sigma_theta_rad: 0.0176, samples: 24}
  - {distance_m: 2.77247, row_px: 19.655677, span_px: 33.477814, sigma_rho_m: 0.01196, sigma_phi_rad: 0.0003532, sigma_theta_rad: 0.02104, samples: 24}
  - {distance_m: 2.883369, row_px: 18.784049, span_px: 31.958783, sigma_rho_m: 0.01078, sigma_phi_rad: 0.0003455, sigma_theta_rad: 0.01922, samples: 24}
  - {distance_m: 2.998703, row_px: 18.208859, span_px: 30.494454, sigma_rho_m: 0.01144, sigma_phi_rad: 0.0003436, sigma_theta_rad: 0.01963, samples: 24}
  - {distance_m: 3.118651, row_px: 17.383575, span_px: 29.479683, sigma_rho_m: 0.01586, sigma_phi_rad: 0.0003524, sigma_theta_rad: 0.02424, samples: 24}
  - {distance_m: 3.243398, row_px: 16.754005, span_px: 28.129636, sigma_rho_m: 0.01623, sigma_phi_rad: 0.00035, sigma_theta_rad: 0.02209, samples: 24}
  - {distance_m: 3.373133, row_px: 16.028904, span_px: 27.582667, sigma_rho_m: 0.01773, sigma_phi_rad: 0.0003587, sigma_theta_rad: 0.02363, samples: 24}
  - {distance_m: 3.508059, row_px: 15.426185, span_px: 26.226736, sigma_rho_m: 0.02452, sigma_phi_rad: 0.0003508, sigma_theta_rad: 0.031, samples: 24}
  - {distance_m: 3.648381, row_px: 14.747609, span_px: 25.311808, sigma_rho_m: 0.02409, sigma_phi_rad: 0.000346, sigma_theta_rad: 0.029, samples: 24}
  - {distance_m: 3.794316, row_px: 14.198263, span_px: 24.26364, sigma_rho_m: 0.02504, sigma_phi_rad: 0.0003322, sigma_theta_rad: 0.03046, samples: 24}
  - {distance_m: 3.946089, row_px: 13.769074, span_px: 22.929241, sigma_rho_m: 0.02915, sigma_phi_rad: 0.0003404, sigma_theta_rad: 0.03345, samples: 24}
  - {distance_m: 4.103933, row_px: 13.076952, span_px: 21.953255, sigma_rho_m: 0.03279, sigma_phi_rad: 0.0003357, sigma_theta_rad: 0.0335, samples: 24}
  - {distance_m: 4.26809, row_px: 12.546828, span_px: 21.145405, sigma_rho_m: 0.03972, sigma_phi_rad: 0.0003279, sigma_theta_rad: 0.03933, samples: 24}
  - {distance_m: 4.438813, row_px: 12.081451, span_px: 20.178375, sigma_rho_m: 0.04102, sigma_phi_rad: 0.0003316, sigma_theta_rad: 0.03916, samples: 24}
  - {distance_m: 4.616366, row_px: 11.516667, span_px: 19.847601, sigma_rho_m: 0.04313, sigma_phi_rad: 0.0003374, sigma_theta_rad: 0.03989, samples: 24}
  - {distance_m: 4.801021, row_px: 11.099477, span_px: 19.000494, sigma_rho_m: 0.03783, sigma_phi_rad: 0.0003301, sigma_theta_rad: 0.03477, samples: 24}
  - {distance_m: 4.993061, row_px: 10.737314, span_px: 18.143685, sigma_rho_m: 0.03365, sigma_phi_rad: 0.0003569, sigma_theta_rad: 0.03032, samples: 24}
  - {distance_m: 5.192784, row_px: 10.269909, span_px: 17.619739, sigma_rho_m: 0.03349, sigma_phi_rad: 0.0003782, sigma_theta_rad: 0.03027, samples: 24}
  - {distance_m: 5.400495, row_px: 9.8218886, span_px: 17.171101, sigma_rho_m: 0.06879, sigma_phi_rad: 0.0003725, sigma_theta_rad: 0.0574, samples: 24}
  - {distance_m: 5.616515, row_px: 9.3553668, span_px: 15.885748, sigma_rho_m: 0.0735, sigma_phi_rad: 0.0003838, sigma_theta_rad: 0.05842, samples: 24}
  - {distance_m: 5.841176, row_px: 9.3009014, span_px: 15.623387, sigma_rho_m: 0.07596, sigma_phi_rad: 0.000356, sigma_theta_rad: 0.05935, samples: 24}
  - {distance_m: 6.074823, row_px: 8.8494052, span_px: 14.696918, sigma_rho_m: 0.07535, sigma_phi_rad: 0.0003419, sigma_theta_rad: 0.05912, samples: 24}
  - {distance_m: 6.317816, row_px: 8.4248332, span_px: 14.072709, sigma_rho_m: 0.05458, sigma_phi_rad: 0.0003449, sigma_theta_rad: 0.03716, samples: 24}
  - {distance_m: 6.570528, row_px: 8.0496017, span_px: 13.836827, sigma_rho_m: 0.05859, sigma_phi_rad: 0.0003482, sigma_theta_rad: 0.04134, samples: 24}
  - {distance_m: 6.833349, row_px: 7.842913, span_px: 13.109001, sigma_rho_m: 0.08574, sigma_phi_rad: 0.0003691, sigma_theta_rad: 0.04847, samples: 24}
  - {distance_m: 7.106683, row_px: 7.392741, span_px: 12.266526, sigma_rho_m: 0.09831, sigma_phi_rad: 0.0003862, sigma_theta_rad: 0.05301, samples: 24}
  - {distance_m: 7.390951, row_px: 7.2998665, span_px: 11.977109, sigma_rho_m: 0.1018, sigma_phi_rad: 0.0004072, sigma_theta_rad: 0.05553, samples: 24}
  - {distance_m: 7.686589, row_px: 6.7989954, span_px: 11.946806, sigma_rho_m: 0.1115, sigma_phi_rad: 0.00042, sigma_theta_rad: 0.05841, samples: 24}
  - {distance_m: 7.994052, row_px: 6.6737436, span_px: 11.712339, sigma_rho_m: 0.09361, sigma_phi_rad: 0.0004477, sigma_theta_rad: 0.05509, samples: 24}
