tether_library(session_lib
  SOURCES child_process.cpp session_launcher.cpp session_log.cpp session_summary.cpp gnuplot.cpp
          trajectory_figure.cpp session_report.cpp walk_stops.cpp localization_summary.cpp
          localization_report.cpp map_check.cpp floor_coverage.cpp capture_log_repair.cpp
          radio_link.cpp session_options.cpp resume_point.cpp
  DEPS tether_common tether_sim tether_explorer_lib tether_learning tether_localization tether_relay
       nlohmann_json::nlohmann_json
       ${OpenCV_LIBS})
tether_program(tether-session SOURCES session_main.cpp
  DEPS tether_session_lib tether_planner tether_occupancy tether_tracker CLI11::CLI11)
add_dependencies(tether-session tether-relay)  # started by --faults
