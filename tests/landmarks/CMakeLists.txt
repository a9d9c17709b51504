tether_test(test_landmarks
  SOURCES test_attention.cpp test_rbf_model.cpp test_heading_warp.cpp test_map_file.cpp
          test_map_area.cpp
  DEPS tether_landmarks tether_learning tether_sim)
