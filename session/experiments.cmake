# The paper's experiments (issue 8): library tether_experiments and the tether-experiment
# program. Included from session/CMakeLists.txt after tether_session_lib.
tether_library(experiments
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/experiment_spec.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_stats.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_consistency.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_observer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_retrieval.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_odometry_tour.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_positions.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_peer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_facing_distance.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_threshold_sweep.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_walk.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_mapping.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_plots.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_report.cpp
    ${CMAKE_CURRENT_LIST_DIR}/experiment_runner.cpp
  DEPS tether_session_lib tether_landmarks tether_features tether_tracker tether_planner_world tether_planner
       tether_fusion tether_sim tether_common nlohmann_json::nlohmann_json ${OpenCV_LIBS})
tether_program(tether-experiment SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_main.cpp
  DEPS tether_experiments CLI11::CLI11)
# It runs the mapping session as a subprocess from its own directory.
add_dependencies(tether-experiment tether-session tether-sim tether-base tether-explorer)
