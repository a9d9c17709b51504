# Fuzz harnesses (README.md here): one fuzz_NAME.cpp per input boundary, seeds in corpus/NAME/.
# With TETHER_FUZZ (clang, scripts/fuzz) each is a libFuzzer program in build-fuzz/fuzz/; in the
# normal build each is linked with corpus_driver.cpp and runs its corpus as a unit test.

set(TETHER_FUZZ_HARNESSES "" CACHE INTERNAL "")
if(TETHER_FUZZ)
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz_libraries.cmake)
endif()

# tether_fuzz_harness(NAME DEPS ... [SOURCES ...]): fuzz_NAME.cpp plus SOURCES, linked with DEPS.
function(tether_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} fuzz_${name}.cpp fuzz_input.cpp ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${TETHER_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_compile_options(${target} PRIVATE ${TETHER_WARNINGS})
  if(TETHER_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  else()
    target_sources(${target} PRIVATE corpus_driver.cpp)
    add_test(NAME fuzz_corpus:${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus:${name} PROPERTIES LABELS unit TIMEOUT 300)
  endif()
  set(TETHER_FUZZ_HARNESSES ${TETHER_FUZZ_HARNESSES} ${name} CACHE INTERNAL "")
endfunction()

tether_fuzz_harness(world_yaml DEPS tether_sim)
tether_fuzz_harness(site_yaml DEPS tether_planner)
tether_fuzz_harness(tracker_params DEPS tether_tracker)
tether_fuzz_harness(helix_calibration DEPS tether_tracker)
tether_fuzz_harness(localizer_params DEPS tether_localization)
tether_fuzz_harness(learn_params DEPS tether_learning)
tether_fuzz_harness(fault_params DEPS tether_relay)
tether_fuzz_harness(camera_calibration DEPS tether_common)
tether_fuzz_harness(map_server DEPS tether_occupancy)
tether_fuzz_harness(map_file DEPS tether_landmarks)
tether_fuzz_harness(feature_map_file DEPS tether_features)
tether_fuzz_harness(carmen_log DEPS tether_datasets)
tether_fuzz_harness(mrclam DEPS tether_datasets)
tether_fuzz_harness(image_codec DEPS tether_common)
tether_fuzz_harness(lcm_messages DEPS tether_common tether_tracker)
# The log readers live in programs (they touch LCM), not in libraries: compiled in here.
tether_fuzz_harness(lcm_log DEPS tether_learning tether_common lcm::lcm
  SOURCES ${TETHER_SOURCE_DIR}/learning/capture_log_reader.cpp
          ${TETHER_SOURCE_DIR}/session/session_log.cpp)

# Every harness, for scripts/fuzz: cmake --build build-fuzz --target tether_fuzz_harnesses.
set(all)
foreach(h ${TETHER_FUZZ_HARNESSES})
  list(APPEND all fuzz_${h})
endforeach()
add_custom_target(tether_fuzz_harnesses DEPENDS ${all})
file(WRITE ${CMAKE_BINARY_DIR}/fuzz_harnesses.txt "${TETHER_FUZZ_HARNESSES}")

# The program that writes the binary seeds with tether's own writers (write_seeds.cpp).
if(NOT TETHER_FUZZ)
  tether_program(tether-fuzz-seeds SOURCES write_seeds.cpp fuzz_input.cpp
    DEPS tether_features tether_landmarks tether_occupancy tether_common lcm::lcm)
endif()
