# TETHER_FUZZ: the module libraries the harnesses link, each made of only the sources the
# harnesses need (the readers and what they call), so that the instrumented build stays short
# enough for CI. Target names are the modules' own, so the harnesses' DEPS read the same in
# both builds. A reader that comes to need another source fails to link here: add the file.

# tether_fuzz_module(MODULE SOURCES file.cpp... DEPS ...): tether_MODULE from MODULE/file.cpp...
function(tether_fuzz_module module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${TETHER_SOURCE_DIR}/${module}/)
  tether_library(${module} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS})
endfunction()

tether_fuzz_module(common
  SOURCES camera_calibration.cpp image_codec.cpp message_validation.cpp occupancy_grid.cpp
          occupancy_grid_lcm.cpp param_reader.cpp pose2.cpp relocation.cpp shell_quote.cpp
          lcm_log_check.cpp lcm_log_reader.cpp message_auth.cpp laser_scan_lcm.cpp
  DEPS Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp OpenSSL::Crypto tether_lcmtypes)
target_include_directories(tether_common SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

tether_fuzz_module(occupancy SOURCES map_server_file.cpp DEPS tether_common yaml-cpp)
tether_fuzz_module(planner SOURCES site_file.cpp DEPS tether_common)
tether_fuzz_module(relay SOURCES fault_params.cpp DEPS tether_common)
tether_fuzz_module(datasets SOURCES carmen_log.cpp mrclam_dataset.cpp DEPS tether_common)

find_path(TETHER_OPENCV_SAMPLES_DIR NAMES fruits.jpg baboon.jpg
  PATHS ${CMAKE_SYSTEM_PREFIX_PATH}
  PATH_SUFFIXES share/doc/opencv-doc/examples/data share/opencv4/samples/data
  NO_DEFAULT_PATH)
tether_fuzz_module(sim
  SOURCES world.cpp texture.cpp camera_errors.cpp laser_params.cpp scene_variants.cpp
          sensor_timing.cpp scalar_field.cpp
  DEPS tether_common)
target_compile_definitions(tether_sim PRIVATE
  TETHER_WORLDS_DIR="${TETHER_SOURCE_DIR}/sim/worlds"
  TETHER_TEXTURE_DIR_DEFAULT="${TETHER_OPENCV_SAMPLES_DIR}")

find_package(PCL 1.13 REQUIRED COMPONENTS common sample_consensus)
tether_fuzz_module(tracker
  SOURCES helix_calibration.cpp helix_levelling.cpp helix_tracker.cpp laser_scan.cpp
          laser_target_tracker.cpp scan_segmenter.cpp three_plane_model.cpp
          tracker_detection.cpp
  DEPS tether_common ${PCL_LIBRARIES})
target_include_directories(tether_tracker SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tether_tracker PRIVATE ${PCL_DEFINITIONS}
  TETHER_HELIX_CALIBRATION_DEFAULT="${TETHER_SOURCE_DIR}/tracker/helix_calibration.yaml"
  TETHER_HELIX_CALIBRATION_REALISTIC="${TETHER_SOURCE_DIR}/tracker/helix_calibration_realistic.yaml")

tether_fuzz_module(landmarks
  SOURCES attention.cpp heading_warp.cpp map_area.cpp map_file.cpp rbf_model.cpp
          tracking_params.cpp
  DEPS tether_common Eigen3::Eigen ${OpenCV_LIBS} tether_nlopt nlohmann_json::nlohmann_json)
tether_fuzz_module(localization SOURCES localizer_params.cpp localizer_params_reader.cpp
  DEPS tether_landmarks)
tether_fuzz_module(learning
  SOURCES feature_distinctiveness.cpp image_attitude.cpp landmark_tracker.cpp
          landmark_fitting.cpp learn_params_reader.cpp map_learner.cpp training_set.cpp
  DEPS tether_landmarks)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d flann calib3d)
tether_fuzz_module(features SOURCES feature_detector.cpp feature_map_file.cpp
  DEPS tether_landmarks tether_common ${OpenCV_LIBS})
