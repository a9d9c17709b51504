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

# tether_test(NAME SOURCES... DEPS ... [LABELS ...] [SERIAL] [TIMEOUT S]): a Catch2 test executable
# registered with CTest. Every test gets a label (unit unless told; SERIAL ones, whole multi-process
# sessions that never run beside other tests, are labelled process) and a timeout (300 s unless told).
function(tether_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE tether_test_main ${ARG_DEPS})
  target_compile_options(${name} PRIVATE ${TETHER_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TETHER_SOURCE_DIR="${TETHER_SOURCE_DIR}"
    TETHER_BINARY_DIR="${CMAKE_BINARY_DIR}"
    TETHER_SHARED_DATA="${TETHER_SHARED_DATA}")
  set(labels ${ARG_LABELS})
  if(ARG_SERIAL)
    list(APPEND labels process)
  endif()
  if(NOT labels)
    set(labels unit)
  endif()
  list(REMOVE_DUPLICATES labels)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # A test that prints "SKIPPED:" (missing real data) is reported by CTest as skipped.
  set(props SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT ${ARG_TIMEOUT})
  if(ARG_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  # --warn NoTests: a test whose name CTest cannot pass to Catch whole (a ';' splits it) ran
  # nothing and passed; now it fails.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests
                       PROPERTIES ${props} TEST_LIST ${name}_TESTS)
  # Labels go in a file CTest reads after the discovered tests: a list of several labels does not
  # survive catch_discover_tests' PROPERTIES.
  set(label_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${label_file}
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${label_file})
endfunction()
