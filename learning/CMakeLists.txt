# Learning a landmark map from tethered captures (paper §1.5): training sets, landmark tracking,
# RBF fitting with cross-validation, the learning report. Library tether_learning (no LCM) and
# the tether-learn program.
find_package(OpenMP)
tether_library(learning
  SOURCES training_set.cpp landmark_tracker.cpp feature_distinctiveness.cpp image_attitude.cpp
          map_learner.cpp learn_params_reader.cpp learning_report.cpp landmark_fitting.cpp
  DEPS tether_landmarks tether_localization tether_common)
if(OpenMP_CXX_FOUND)
  target_link_libraries(tether_learning PUBLIC OpenMP::OpenMP_CXX)
endif()

# The program reads LCM logs (CAPTURE events) besides session and image folders.
tether_program(tether-learn SOURCES learn_main.cpp capture_log_reader.cpp
  DEPS tether_learning tether_common tether_lcmtypes CLI11::CLI11 nlohmann_json::nlohmann_json)
