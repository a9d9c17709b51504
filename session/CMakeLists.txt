if(TARGET tether_sim)
  tether_library(session_lib
    SOURCES child_process.cpp session_log.cpp session_summary.cpp gnuplot.cpp session_report.cpp
    DEPS tether_common tether_sim tether_explorer_lib nlohmann_json::nlohmann_json ${OpenCV_LIBS})
  tether_program(tether-session SOURCES session_main.cpp DEPS tether_session_lib CLI11::CLI11)
endif()

# The paper's experiments (tether-experiment), declared in their own fragment.
include(${CMAKE_CURRENT_SOURCE_DIR}/experiments.cmake OPTIONAL)
