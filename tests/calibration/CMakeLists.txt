tether_test(test_calibration SOURCES test_calibration.cpp
  DEPS tether_calibration tether_sim tether_common)
tether_test(test_calibrate_camera_process LABELS process SOURCES test_calibrate_camera_process.cpp
  DEPS tether_common)
add_dependencies(test_calibrate_camera_process tether-sim tether-calibrate-camera)
