# Helix tracker look-up table: pattern row (and span) in the image vs distance.
# Built by tether-calibrate-helix; see tracker/README.md.
format: tether_helix_calibration
version: 2
camera: {width: 640, height: 480, fx: 554.2562584, fy: 554.2562584, cx: 319.5, cy: 239.5}
mount: {yaw_deg: 0, pitch_deg: 0, roll_deg: 0}
tilt_sigma_deg: 0.0041584
camera_forward_m: 0
camera_height_m: 0.4999996
entries:
  - {distance_m: 1, row_px: 59.07434, span_px: 100.21856, sigma_rho_m: 0.000282, sigma_phi_rad: 0.0003665, sigma_theta_rad: 0.003217, samples: 24}
  - {distance_m: 1.04, row_px: 56.497693, span_px: 95.898769, sigma_rho_m: 0.0002452, sigma_phi_rad: 0.0003455, sigma_theta_rad: 0.003098, samples: 24}
  - {distance_m: 1.0816, row_px: 54.079104, span_px: 91.762986, sigma_rho_m: 0.0003122, sigma_phi_rad: 0.000355, sigma_theta_rad: 0.00349, samples: 24}
  - {distance_m: 1.124864, row_px: 51.754186, span_px: 87.861752, sigma_rho_m: 0.0003149, sigma_phi_rad: 0.0003599, sigma_theta_rad: 0.003651, samples: 24}
  - {distance_m: 1.169859, row_px: 49.550427, span_px: 84.067686, sigma_rho_m: 0.0004825, sigma_phi_rad: 0.0003595, sigma_theta_rad: 0.004342, samples: 24}
  - {distance_m: 1.216653, row_px: 47.424854, span_px: 80.576009, sigma_rho_m: 0.0004967, sigma_phi_rad: 0.0003806, sigma_theta_rad: 0.004424, samples: 24}
  - {distance_m: 1.265319, row_px: 45.44242, span_px: 77.076162, sigma_rho_m: 0.0005804, sigma_phi_rad: 0.0003666, sigma_theta_rad: 0.00447, samples: 24}
  - {distance_m: 1.315932, row_px: 43.512228, span_px: 73.869505, sigma_rho_m: 0.0006637, sigma_phi_rad: 0.0003599, sigma_theta_rad: 0.004386, samples: 24}
  - {distance_m: 1.368569, row_px: 41.710385, span_px: 70.707002, sigma_rho_m: 0.0005522, sigma_phi_rad: 0.0003754, sigma_theta_rad: 0.004049, samples: 24}
  - {distance_m: 1.423312, row_px: 39.947961, span_px: 67.789422, sigma_rho_m: 0.0006664, sigma_phi_rad: 0.0003627, sigma_theta_rad: 0.004342, samples: 24}
  - {distance_m: 1.480244, row_px: 38.265399, span_px: 65.00876, sigma_rho_m: 0.0005858, sigma_phi_rad: 0.0003775, sigma_theta_rad: 0.004168, samples: 24}
  - {distance_m: 1.539454, row_px: 36.706795, span_px: 62.219248, sigma_rho_m: 0.0006334, sigma_phi_rad: 0.0003617, sigma_theta_rad: 0.004167, samples: 24}
  - {distance_m: 1.601032, row_px: 35.171361, span_px: 59.678404, sigma_rho_m: 0.000657, sigma_phi_rad: 0.0003517, sigma_theta_rad: 0.004189, samples: 24}
  - {distance_m: 1.665074, row_px: 33.715015, span_px: 57.283374, sigma_rho_m: 0.0007968, sigma_phi_rad: 0.000351, sigma_theta_rad: 0.00435, samples: 24}
  - {distance_m: 1.731676, row_px: 32.357411, span_px: 54.805808, sigma_rho_m: 0.0007975, sigma_phi_rad: 0.0003357, sigma_theta_rad: 0.004305, samples: 24}
  - {distance_m: 1.800944, row_px: 30.999795, span_px: 52.57484, sigma_rho_m: 0.000714, sigma_phi_rad: 0.000354, sigma_theta_rad: 0.004636, samples: 24}
  - {distance_m: 1.872981, row_px: 29.715495, span_px: 50.461759, sigma_rho_m: 0.0009379, sigma_phi_rad: 0.0003382, sigma_theta_rad: 0.004986, samples: 24}
  - {distance_m: 1.9479, row_px: 28.478845, span_px: 48.446016, sigma_rho_m: 0.0007428, sigma_phi_rad: 0.0003332, sigma_theta_rad: 0.004883, samples: 24}
  - {distance_m: 2.025817, row_px: 27.363984, span_px: 46.346925, sigma_rho_m: 0.0008361, sigma_phi_rad: 0.0003531, sigma_theta_rad: 0.00555, samples: 24}
  - {distance_m: 2.106849, row_px: 26.238537, span_px: 44.49706, sigma_rho_m: 0.001288, sigma_phi_rad: 0.000367, sigma_theta_rad: 0.006407, samples: 24}
  - {distance_m: 2.191123, row_px: 25.161248, span_px: 42.720192, sigma_rho_m: 0.001408, sigma_phi_rad: 0.0003623, sigma_theta_rad: 0.006488, samples: 24}
  - {distance_m: 2.278768, row_px: 24.131158, span_px: 41.021101, sigma_rho_m: 0.002187, sigma_phi_rad: 0.0003444, sigma_theta_rad: 0.007146, samples: 24}
  - {distance_m: 2.369919, row_px: 23.192003, span_px: 39.261392, sigma_rho_m: 0.002412, sigma_phi_rad: 0.0003536, sigma_theta_rad: 0.008393, samples: 24}
  - {distance_m: 2.464716, row_px: 22.247954, span_px: 37.731229, sigma_rho_m: 0.002283, sigma_phi_rad: 0.0003256, sigma_theta_rad: 0.007994, samples: 24}
  - {distance_m: 2.563304, row_px: 21.346796, span_px: 36.223173, sigma_rho_m: 0.002185, sigma_phi_rad: 0.0003514, sigma_theta_rad: 0.008442, samples: 24}
  - {distance_m: 2.665836, row_px: 20.472653, span_px: 34.772857, sigma_rho_m: 0.00349, sigma_phi_rad: 0.0003676, sigma_theta_rad: 0.01038, samples: 24}
  - {distance_m: 2.77247, row_px: 19.653616, span_px: 33.408133, sigma_rho_m: 0.004173, sigma_phi_rad: 0.0003532, sigma_theta_rad: 0.01081, samples: 24}
  - {distance_m: 2.883369, row_px: 18.843158, span_px: 32.016821, sigma_rho_m: 0.00425, sigma_phi_rad: 0.0003455, sigma_theta_rad: 0.01086, samples: 24}
  - {distance_m: 2.998703, row_px: 18.143902, span_px: 30.671537, sigma_rho_m: 0.00432, sigma_phi_rad: 0.0003436, sigma_theta_rad: 0.01103, samples: 24}
  - {distance_m: 3.118651, row_px: 17.399554, span_px: 29.493942, sigma_rho_m: 0.003444, sigma_phi_rad: 0.0003524, sigma_theta_rad: 0.009599, samples: 24}
  - {distance_m: 3.243398, row_px: 16.699326, span_px: 28.326426, sigma_rho_m: 0.003805, sigma_phi_rad: 0.00035, sigma_theta_rad: 0.009313, samples: 24}
  - {distance_m: 3.373133, row_px: 16.042066, span_px: 27.260408, sigma_rho_m: 0.005399, sigma_phi_rad: 0.0003587, sigma_theta_rad: 0.01088, samples: 24}
  - {distance_m: 3.508059, row_px: 15.400816, span_px: 26.184244, sigma_rho_m: 0.005842, sigma_phi_rad: 0.0003508, sigma_theta_rad: 0.01142, samples: 24}
  - {distance_m: 3.648381, row_px: 14.773192, span_px: 25.154982, sigma_rho_m: 0.005953, sigma_phi_rad: 0.000346, sigma_theta_rad: 0.01192, samples: 24}
  - {distance_m: 3.794316, row_px: 14.192783, span_px: 24.157977, sigma_rho_m: 0.006185, sigma_phi_rad: 0.0003322, sigma_theta_rad: 0.01189, samples: 24}
  - {distance_m: 3.946089, row_px: 13.678369, span_px: 23.070531, sigma_rho_m: 0.008664, sigma_phi_rad: 0.0003404, sigma_theta_rad: 0.01377, samples: 24}
  - {distance_m: 4.103933, row_px: 13.090714, span_px: 22.159237, sigma_rho_m: 0.01076, sigma_phi_rad: 0.0003357, sigma_theta_rad: 0.01514, samples: 24}
  - {distance_m: 4.26809, row_px: 12.576637, span_px: 21.28328, sigma_rho_m: 0.01134, sigma_phi_rad: 0.0003279, sigma_theta_rad: 0.01566, samples: 24}
  - {distance_m: 4.438813, row_px: 12.079876, span_px: 20.457919, sigma_rho_m: 0.01169, sigma_phi_rad: 0.0003316, sigma_theta_rad: 0.01623, samples: 24}
  - {distance_m: 4.616366, row_px: 11.596126, span_px: 19.679308, sigma_rho_m: 0.009719, sigma_phi_rad: 0.0003374, sigma_theta_rad: 0.01559, samples: 24}
  - {distance_m: 4.801021, row_px: 11.14521, span_px: 18.937749, sigma_rho_m: 0.007103, sigma_phi_rad: 0.0003301, sigma_theta_rad: 0.01466, samples: 24}
  - {distance_m: 4.993061, row_px: 10.712195, span_px: 18.203974, sigma_rho_m: 0.01033, sigma_phi_rad: 0.0003569, sigma_theta_rad: 0.01753, samples: 24}
  - {distance_m: 5.192784, row_px: 10.284913, span_px: 17.519775, sigma_rho_m: 0.0111, sigma_phi_rad: 0.0003782, sigma_theta_rad: 0.01957, samples: 24}
  - {distance_m: 5.400495, row_px: 9.8702373, span_px: 16.902867, sigma_rho_m: 0.01491, sigma_phi_rad: 0.0003725, sigma_theta_rad: 0.02239, samples: 24}
  - {distance_m: 5.616515, row_px: 9.4496413, span_px: 16.064749, sigma_rho_m: 0.02171, sigma_phi_rad: 0.0003838, sigma_theta_rad: 0.02501, samples: 24}
  - {distance_m: 5.841176, row_px: 9.1753376, span_px: 15.488395, sigma_rho_m: 0.02052, sigma_phi_rad: 0.000356, sigma_theta_rad: 0.02318, samples: 24}
  - {distance_m: 6.074823, row_px: 8.7936278, span_px: 14.820046, sigma_rho_m: 0.01976, sigma_phi_rad: 0.0003419, sigma_theta_rad: 0.0223, samples: 24}
  - {distance_m: 6.317816, row_px: 8.4258125, span_px: 14.231562, sigma_rho_m: 0.01784, sigma_phi_rad: 0.0003449, sigma_theta_rad: 0.02042, samples: 24}
  - {distance_m: 6.570528, row_px: 8.0902227, span_px: 13.720248, sigma_rho_m: 0.01042, sigma_phi_rad: 0.0003482, sigma_theta_rad: 0.01931, samples: 24}
  - {distance_m: 6.833349, row_px: 7.7990232, span_px: 13.199931, sigma_rho_m: 0.01163, sigma_phi_rad: 0.0003691, sigma_theta_rad: 0.02069, samples: 24}
  - {distance_m: 7.106683, row_px: 7.4555268, span_px: 12.610855, sigma_rho_m: 0.01251, sigma_phi_rad: 0.000379, sigma_theta_rad: 0.02229, samples: 24}
  - {distance_m: 7.390951, row_px: 7.1913443, span_px: 12.230208, sigma_rho_m: 0.01345, sigma_phi_rad: 0.0003975, sigma_theta_rad: 0.02404, samples: 24}
  - {distance_m: 7.686589, row_px: 6.8877317, span_px: 11.678102, sigma_rho_m: 0.01363, sigma_phi_rad: 0.0004057, sigma_theta_rad: 0.02458, samples: 24}
  - {distance_m: 7.994052, row_px: 6.6403486, span_px: 11.326233, sigma_rho_m: 0.01333, sigma_phi_rad: 0.0004222, sigma_theta_rad: 0.02628, samples: 24}
