# The viewer: drawing library tether_viewer (no LCM bus: decoded messages in, cv::Mat out) and
# the tether-view program (live subscriber or log reader).
tether_library(viewer
  SOURCES map_transform.cpp view_state.cpp frame_clock.cpp map_renderer.cpp camera_panel.cpp
          status_panel.cpp viewer.cpp frame_outputs.cpp
  DEPS tether_sim tether_common tether_lcmtypes Eigen3::Eigen ${OpenCV_LIBS})
target_include_directories(tether_viewer SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

tether_program(tether-view SOURCES view_main.cpp
  DEPS tether_viewer tether_common CLI11::CLI11)
