# Tests of the experiments library (experiments/).
tether_test(test_experiment
  SOURCES test_experiment_parts.cpp
          test_experiment_facing_distance.cpp
          test_experiment_pipeline.cpp
          test_experiment_walk_filter.cpp
  DEPS tether_experiments)
# The calibration of the explorer camera runs the simulator and the calibration program.
add_dependencies(test_experiment tether-sim tether-calibrate-camera)
