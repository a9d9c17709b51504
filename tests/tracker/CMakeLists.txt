tether_test(test_tracker
  SOURCES test_laser_target_tracker.cpp test_laser_tracker_realistic.cpp
  DEPS tether_tracker tether_sim)
tether_test(test_helix_tracker
  SOURCES test_helix_tracker.cpp test_helix_tracker_realistic.cpp
  DEPS tether_tracker tether_sim)
