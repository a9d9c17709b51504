# tether-bench: one executable; every bench/suite_*.cpp registers one suite (suite_registry.h).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(bench_libs)
foreach(lib sim calibration tracker planner planner_world fusion landmarks learning localization features datasets viewer session_lib explorer_lib base_lib logtool property)
  list(APPEND bench_libs tether_${lib})
endforeach()
tether_program(tether-bench SOURCES ${bench_sources}
  DEPS tether_common CLI11::CLI11 nlohmann_json::nlohmann_json ${bench_libs})
# Suites that run the repository's scripts (fuzz: scripts/fuzz) find them here.
target_compile_definitions(tether-bench PRIVATE TETHER_SOURCE_DIR="${TETHER_SOURCE_DIR}")
