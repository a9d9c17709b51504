set(sim_test_sources test_laser_model.cpp test_sensor_profile.cpp test_realistic_laser.cpp
                     test_sensor_timing.cpp test_camera_optics.cpp test_camera_errors.cpp
                     test_scene_variants.cpp)
foreach(optional test_world.cpp test_camera_renderer.cpp test_odometry_model.cpp
                 test_simulation.cpp test_top_down_map.cpp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${optional})
    list(APPEND sim_test_sources ${optional})
  endif()
endforeach()
tether_test(test_sim SOURCES ${sim_test_sources} DEPS tether_sim tether_calibration)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test_sim_process.cpp AND TARGET tether-sim)
  tether_test(test_sim_process SOURCES test_sim_process.cpp DEPS tether_sim tether_common)
  add_dependencies(test_sim_process tether-sim)
endif()
