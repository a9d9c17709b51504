tether_library(common
  SOURCES pose2.cpp tracker_relation.cpp param_reader.cpp lcm_node.cpp image_codec.cpp
          message_validation.cpp shutdown_signal.cpp waypoint_controller.cpp number_list.cpp
          shell_quote.cpp relocation.cpp occupancy_grid.cpp occupancy_grid_lcm.cpp
          status_message.cpp camera_calibration.cpp lcm_log_reader.cpp lcm_log_check.cpp
          message_auth.cpp heap_retention.cpp laser_scan_lcm.cpp
  DEPS Eigen3::Eigen ${OpenCV_LIBS} yaml-cpp OpenSSL::Crypto tether_lcmtypes)
target_include_directories(tether_common SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
