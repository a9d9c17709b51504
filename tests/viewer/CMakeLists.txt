tether_test(test_viewer
  SOURCES session_log_fixture.cpp test_map_transform.cpp test_frame_clock.cpp
          test_view_state.cpp test_viewer_render.cpp test_tether_view_program.cpp
  DEPS tether_viewer tether_common)
add_dependencies(test_viewer tether-view)
