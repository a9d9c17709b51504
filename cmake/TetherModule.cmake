# Small helpers so that every module folder declares its library and programs the same way.

# tether_library(NAME SOURCES... DEPS ...): a static library tether_NAME with project warnings.
function(tether_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(tether_${name} STATIC ${ARG_SOURCES})
  target_include_directories(tether_${name} PUBLIC ${TETHER_SOURCE_DIR})
  target_link_libraries(tether_${name} PUBLIC ${ARG_DEPS})
  target_compile_options(tether_${name} PRIVATE ${TETHER_WARNINGS})
endfunction()

# tether_program(NAME SOURCES... DEPS ...): an executable put in build/bin.
function(tether_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${TETHER_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()

# tether_test(NAME SOURCES... DEPS ... [LABELS ...] [SERIAL]): a Catch2 test executable registered
# with CTest. SERIAL tests (whole multi-process sessions) never run beside other tests.
function(tether_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tether_test_main ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${TETHER_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TETHER_SOURCE_DIR="${TETHER_SOURCE_DIR}"
    TETHER_BINARY_DIR="${CMAKE_BINARY_DIR}"
    TETHER_SHARED_DATA="${TETHER_SHARED_DATA}")
  # A test that prints "SKIPPED:" (missing real data) is reported by CTest as skipped.
  set(props SKIP_REGULAR_EXPRESSION "SKIPPED:")
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  if(ARG_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  # --warn NoTests: a test whose name CTest cannot pass to Catch whole (a ';' splits it) ran
  # nothing and passed; now it fails.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests
                       PROPERTIES ${props})
endfunction()
