# Robot trackers (library tether_tracker): laser three-plane target, helix visual target.
find_package(PCL 1.13 REQUIRED COMPONENTS common sample_consensus)
tether_library(tracker
  SOURCES tracker_detection.cpp laser_scan.cpp three_plane_model.cpp scan_segmenter.cpp
          laser_target_tracker.cpp helix_calibration.cpp helix_levelling.cpp
          helix_mount_fit.cpp helix_tracker.cpp
  DEPS tether_common Eigen3::Eigen ${OpenCV_LIBS} ${PCL_LIBRARIES})
target_include_directories(tether_tracker SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tether_tracker PRIVATE ${PCL_DEFINITIONS}
  TETHER_HELIX_CALIBRATION_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/helix_calibration.yaml"
  TETHER_HELIX_CALIBRATION_REALISTIC="${CMAKE_CURRENT_SOURCE_DIR}/helix_calibration_realistic.yaml")

# tether-calibrate-helix: builds the helix tracker's look-up table from simulated base-camera
# images at known distances (tracker/README.md).
tether_program(tether-calibrate-helix SOURCES calibrate_helix_main.cpp
  DEPS tether_tracker tether_sim tether_common CLI11::CLI11)
