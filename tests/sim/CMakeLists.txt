set(sim_test_sources test_laser_model.cpp test_sensor_profile.cpp test_realistic_laser.cpp
                     test_sensor_timing.cpp test_camera_optics.cpp test_camera_errors.cpp
                     test_scene_variants.cpp test_world.cpp test_camera_renderer.cpp
                     test_odometry_model.cpp test_simulation.cpp)
tether_test(test_sim SOURCES ${sim_test_sources} DEPS tether_sim tether_calibration)
tether_test(test_sim_process LABELS process SOURCES test_sim_process.cpp DEPS tether_sim tether_common)
add_dependencies(test_sim_process tether-sim)
tether_test(test_scalar_field SOURCES test_scalar_field.cpp DEPS tether_sim)
