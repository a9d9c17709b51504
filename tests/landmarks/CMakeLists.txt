tether_test(test_landmarks
  SOURCES test_attention.cpp test_rbf_model.cpp test_heading_warp.cpp test_map_file.cpp
          test_training_set.cpp test_tracking.cpp test_capture_log.cpp
          test_feature_distinctiveness.cpp test_map_area.cpp test_image_texture.cpp
          ${TETHER_SOURCE_DIR}/landmarks/capture_log_reader.cpp
  DEPS tether_landmarks tether_sim tether_lcmtypes)

# Single-image localization tests (landmarks/localization.cmake is their library side).
include(${CMAKE_CURRENT_SOURCE_DIR}/localization.cmake)
