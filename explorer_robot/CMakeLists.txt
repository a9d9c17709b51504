# The explorer robot: its logic (libraries, no LCM) and the tether-explorer process.
tether_library(explorer_lib
  SOURCES capture_store.cpp mission.cpp
  DEPS tether_common ${OpenCV_LIBS})
# The mapping mission: EKF, legs planned on the base's floor grid, capture records.
tether_library(explorer_mapping SOURCES mapping_node.cpp
  DEPS tether_explorer_lib tether_planner tether_fusion)
# The single-robot mission (visual fixes fused with odometry): no LCM, no planner.
tether_library(explorer_walk SOURCES localization_walk.cpp DEPS tether_common tether_fusion)
# Where to look at a stop, from the learned map.
tether_library(explorer_view SOURCES map_view_chooser.cpp
  DEPS tether_explorer_walk tether_localization)
tether_program(tether-explorer
  SOURCES explorer_main.cpp mapping_process.cpp single_robot_process.cpp
  DEPS tether_explorer_mapping tether_explorer_walk tether_explorer_view tether_occupancy
       tether_planner tether_fusion CLI11::CLI11)
