# Pose filters (library tether_fusion): odometry prediction, absolute-pose and range-bearing updates,
# Mahalanobis gating, an odometry buffer for late observations, and a joint multi-robot EKF.
tether_library(fusion
  SOURCES chi_square.cpp gated_update.cpp odometry_noise.cpp range_bearing.cpp pose_ekf.cpp multi_robot_ekf.cpp
          visual_fix_noise.cpp
  DEPS tether_common Eigen3::Eigen)
