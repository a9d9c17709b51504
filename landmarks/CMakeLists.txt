# Landmark learning (paper §1.5): library tether_landmarks (no LCM) and the tether-learn program.
find_package(OpenMP)
tether_library(landmarks
  SOURCES attention.cpp heading_warp.cpp landmark_tracker.cpp rbf_model.cpp landmark_map.cpp
          map_file.cpp training_set.cpp map_learner.cpp landmark_fitting.cpp learn_params_reader.cpp
          feature_distinctiveness.cpp map_area.cpp image_attitude.cpp
          learning_report.cpp
  DEPS tether_common Eigen3::Eigen ${OpenCV_LIBS} tether_nlopt nlohmann_json::nlohmann_json)
if(OpenMP_CXX_FOUND)
  target_link_libraries(tether_landmarks PUBLIC OpenMP::OpenMP_CXX)
endif()

# The program reads LCM logs (CAPTURE events) besides session and image folders.
tether_program(tether-learn SOURCES learn_main.cpp capture_log_reader.cpp
  DEPS tether_landmarks tether_common tether_lcmtypes CLI11::CLI11 nlohmann_json::nlohmann_json)

# Single-image localization, declared in its own fragment.
include(${CMAKE_CURRENT_SOURCE_DIR}/localization.cmake OPTIONAL)
