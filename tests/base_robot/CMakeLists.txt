tether_test(test_base_robot
  SOURCES test_base_tracker_node.cpp test_helix_base_fallback.cpp
  DEPS tether_base_lib tether_tracker tether_sim)
tether_test(test_tether_base_process
  SOURCES test_tether_base_process.cpp
  DEPS tether_sim tether_planner tether_common
  LABELS process)
add_dependencies(test_tether_base_process tether-base tether-sim)
