tether_test(test_fusion
  SOURCES test_chi_square.cpp test_range_bearing.cpp test_pose_ekf.cpp test_multi_robot_ekf.cpp
  DEPS tether_fusion)
