tether_test(test_features
  SOURCES test_camera_geometry.cpp test_triangulation.cpp test_pose_solvers.cpp
          test_capture_attitude.cpp
          test_feature_map_file.cpp
  DEPS tether_features tether_learning)
# The peer on rendered captures of the tiny world (the tiny-map fixture's views).
tether_test(test_feature_localization LABELS process slow
  SOURCES test_feature_localization.cpp ../explorer_robot/tiny_map_fixture.cpp
  DEPS tether_features tether_learning tether_planner_world tether_sim tether_occupancy
    nlohmann_json::nlohmann_json)
add_dependencies(test_feature_localization tether-map-features tether-localize)
