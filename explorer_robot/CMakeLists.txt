tether_library(explorer_lib
  SOURCES capture_store.cpp mission.cpp
  DEPS tether_common ${OpenCV_LIBS})
if(TARGET tether_fusion)
  # The single-robot mission (visual fixes fused with odometry): no LCM, no planner.
  tether_library(explorer_walk SOURCES localization_walk.cpp DEPS tether_common tether_fusion)
endif()
if(TARGET tether_fusion AND TARGET tether_landmarks)
  # Where to look at a stop, from the learned map.
  tether_library(explorer_view SOURCES map_view_chooser.cpp
    DEPS tether_explorer_walk tether_landmarks)
endif()
if(TARGET tether_planner_world AND TARGET tether_fusion)
  tether_library(explorer_plan SOURCES plan_from_world.cpp DEPS tether_explorer_lib tether_planner_world)
  tether_program(tether-explorer SOURCES explorer_main.cpp
    DEPS tether_explorer_plan tether_explorer_walk tether_explorer_view tether_fusion CLI11::CLI11)
endif()
