tether_library(explorer_lib
  SOURCES capture_store.cpp mission.cpp
  DEPS tether_common ${OpenCV_LIBS})
if(TARGET tether_planner_world AND TARGET tether_fusion)
  tether_library(explorer_plan SOURCES plan_from_world.cpp DEPS tether_explorer_lib tether_planner_world)
  tether_program(tether-explorer SOURCES explorer_main.cpp
    DEPS tether_explorer_plan tether_fusion CLI11::CLI11)
endif()
