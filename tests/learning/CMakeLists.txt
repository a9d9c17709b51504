tether_test(test_learning
  SOURCES test_training_set.cpp test_tracking.cpp test_capture_log.cpp
          test_feature_distinctiveness.cpp ${TETHER_SOURCE_DIR}/learning/capture_log_reader.cpp
  DEPS tether_learning tether_sim tether_lcmtypes)
