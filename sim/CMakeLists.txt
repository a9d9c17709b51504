# Simulator: world model, laser, cameras, bodies and odometry (library tether_sim), and the
# tether-sim process that stands in for the hardware drivers.

# The world textures are opencv-doc's sample photographs (Debian package opencv-doc). The
# directory found here is only a default: $TETHER_TEXTURE_DIR or a world's texture_dir override it.
find_path(TETHER_OPENCV_SAMPLES_DIR NAMES fruits.jpg baboon.jpg
  PATHS ${CMAKE_SYSTEM_PREFIX_PATH}
  PATH_SUFFIXES share/doc/opencv-doc/examples/data share/opencv4/samples/data
  NO_DEFAULT_PATH)
if(NOT TETHER_OPENCV_SAMPLES_DIR)
  message(WARNING "opencv-doc sample images not found: set TETHER_TEXTURE_DIR to run the simulator")
  set(TETHER_OPENCV_SAMPLES_DIR "")
endif()

set(sim_sources world.cpp texture.cpp laser_model.cpp laser_params.cpp realistic_laser.cpp
                diff_drive.cpp odometry_model.cpp sensor_profile.cpp sensor_timing.cpp
                floor_plan_export.cpp camera_errors.cpp camera_optics.cpp camera_image.cpp
                floor_rocking.cpp scene_variants.cpp chessboard_views.cpp camera_renderer.cpp
                top_down_map.cpp simulation.cpp scalar_field.cpp property_sensor.cpp)

tether_library(sim SOURCES ${sim_sources}
  DEPS tether_common tether_occupancy Eigen3::Eigen ${OpenCV_LIBS})
target_include_directories(tether_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(tether_sim PRIVATE
  TETHER_WORLDS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/worlds"
  TETHER_TEXTURE_DIR_DEFAULT="${TETHER_OPENCV_SAMPLES_DIR}")

tether_program(tether-sim SOURCES tether_sim_main.cpp
  DEPS tether_sim tether_common CLI11::CLI11)
