# The structure-based peer (issue 28): library tether_features (no LCM) and tether-map-features.
# tether-localize --method features uses it too (localization/CMakeLists.txt).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d)
find_package(OpenMP)
tether_library(features
  SOURCES camera_geometry.cpp capture_attitude.cpp feature_detector.cpp feature_map_file.cpp triangulation.cpp
          feature_map_builder.cpp pose_solvers.cpp feature_localizer.cpp feature_fix_json.cpp
  DEPS tether_learning tether_common Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
if(OpenMP_CXX_FOUND)
  target_link_libraries(tether_features PUBLIC OpenMP::OpenMP_CXX)
endif()

tether_program(tether-map-features SOURCES map_features_main.cpp
  DEPS tether_features CLI11::CLI11 nlohmann_json::nlohmann_json)
