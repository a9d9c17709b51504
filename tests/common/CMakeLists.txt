tether_test(test_common
  SOURCES test_pose2.cpp test_tracker_relation.cpp test_param_reader.cpp test_image_codec.cpp
          test_lcm_log_reader.cpp test_message_auth.cpp
          test_lcm_node.cpp test_lcm_decode.cpp test_message_validation.cpp
          test_waypoint_controller.cpp test_shell_quote.cpp test_laser_scan_lcm.cpp
  DEPS tether_common)
tether_program(tether-test-lcm-echo SOURCES lcm_echo_main.cpp DEPS tether_common)
add_dependencies(test_common tether-test-lcm-echo)
# These tests forge messages' counts and bodies around the generated coders: gcc 12, inlining
# them, then warns inside lcm_coretypes.h and the generated headers (false -Warray-bounds and
# -Wmaybe-uninitialized on the hash that decode reads first, -Wstringop-overflow on the int16
# ranges of a laser scan).
set_source_files_properties(test_lcm_node.cpp test_lcm_decode.cpp test_message_validation.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-array-bounds;-Wno-maybe-uninitialized;-Wno-stringop-overflow")
