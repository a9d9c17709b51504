tether_library(explorer_lib
  SOURCES capture_store.cpp waypoint_controller.cpp mission.cpp
  DEPS tether_common ${OpenCV_LIBS})
if(TARGET tether_planner AND TARGET tether_sim AND TARGET tether_fusion AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plan_from_world.cpp)
  tether_library(explorer_plan SOURCES plan_from_world.cpp DEPS tether_explorer_lib tether_planner tether_sim)
  tether_program(tether-explorer SOURCES explorer_main.cpp
    DEPS tether_explorer_plan tether_fusion CLI11::CLI11)
endif()
