tether_test(test_explorer_robot
  SOURCES test_capture_store.cpp test_mission.cpp test_mapping_node.cpp
  DEPS tether_explorer_mapping tether_base_lib tether_occupancy tether_sim)
tether_test(test_localization_walk SOURCES test_localization_walk.cpp DEPS tether_explorer_walk)
# Three processes on one bus: runs alone.
tether_test(test_single_robot_process SERIAL LABELS slow
  SOURCES test_single_robot_process.cpp tiny_map_fixture.cpp
  DEPS tether_session_lib tether_explorer_view tether_learning tether_planner_world tether_sim
    tether_occupancy tether_lcmtypes)
add_dependencies(test_single_robot_process tether-explorer tether-localize tether-sim)
