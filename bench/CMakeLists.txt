# tether-bench: one executable, one suite per module. Suites register themselves in suites.cpp.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
tether_program(tether-bench SOURCES ${bench_sources}
  DEPS tether_common CLI11::CLI11 nlohmann_json::nlohmann_json ${TETHER_BENCH_LIBS})
