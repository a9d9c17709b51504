tether_test(test_explorer_robot
  SOURCES test_capture_store.cpp test_mission.cpp
  DEPS tether_explorer_lib)
