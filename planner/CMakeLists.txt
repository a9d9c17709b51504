# Seed-spreader coverage plans, random test poses and walks (library tether_planner, common
# only), plus the World -> FloorMap bridge and drawing (tether_planner_world) and tether-plan,
# built when the simulator library exists.
tether_library(planner
  SOURCES floor_map.cpp grid_floor.cpp router.cpp coverage_plan.cpp station_choice.cpp
          site_file.cpp random_poses.cpp plan_json.cpp
  DEPS tether_common tether_occupancy nlohmann_json::nlohmann_json ${OpenCV_LIBS})
tether_library(planner_world SOURCES world_floor_map.cpp DEPS tether_planner tether_sim)
tether_program(tether-plan SOURCES plan_main.cpp
  DEPS tether_planner_world CLI11::CLI11 ${OpenCV_LIBS})
