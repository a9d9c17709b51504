# Tests of the experiments library (session/experiments.cmake), included from
# tests/session/CMakeLists.txt.
tether_test(test_experiment
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_experiment_parts.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_experiment_facing_distance.cpp
          ${CMAKE_CURRENT_LIST_DIR}/test_experiment_pipeline.cpp
  DEPS tether_experiments)
# The calibration of the explorer camera runs the simulator and the calibration program.
add_dependencies(test_experiment tether-sim tether-calibrate-camera)
