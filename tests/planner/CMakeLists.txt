tether_test(test_planner
  SOURCES test_coverage_plan.cpp test_random_poses.cpp test_plan_json.cpp
  DEPS tether_planner)
tether_test(test_planner_world SOURCES test_world_floor_map.cpp DEPS tether_planner_world)
