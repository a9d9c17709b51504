# The paper's experiments (§1.6): library tether_experiments and the tether-experiment program,
# which runs mapping sessions (tether-session) and evaluates maps against the simulator's truth.
tether_library(experiments
  SOURCES
    experiment_spec.cpp
    experiment_stats.cpp
    experiment_consistency.cpp
    experiment_observer.cpp
    experiment_retrieval.cpp
    experiment_odometry_tour.cpp
    experiment_positions.cpp
    experiment_peer.cpp
    experiment_facing_distance.cpp
    experiment_threshold_sweep.cpp
    experiment_walk_filter.cpp
    experiment_walk.cpp
    experiment_mapping.cpp
    experiment_plots.cpp
    experiment_report.cpp
    experiment_runner.cpp
    demo_summary.cpp
  DEPS tether_session_lib tether_learning tether_localization tether_features tether_tracker
       tether_planner_world tether_planner tether_explorer_walk tether_fusion tether_sim
       tether_common nlohmann_json::nlohmann_json ${OpenCV_LIBS})
tether_program(tether-experiment SOURCES experiment_main.cpp
  DEPS tether_experiments CLI11::CLI11)
# It runs the mapping session as a subprocess from its own directory.
add_dependencies(tether-experiment tether-session tether-sim tether-base tether-explorer)
