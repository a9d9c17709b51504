# Camera calibration from chessboard images: library tether_calibration (no LCM, no simulator)
# and the program tether-calibrate-camera.
tether_library(calibration SOURCES chessboard_calibration.cpp DEPS tether_common ${OpenCV_LIBS})
tether_program(tether-calibrate-camera SOURCES calibrate_camera_main.cpp
  DEPS tether_calibration tether_common CLI11::CLI11)
