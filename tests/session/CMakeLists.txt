if(TARGET tether-session AND TARGET tether-base AND TARGET tether-explorer)
  # Whole sessions: several processes each, so they run one at a time.
  tether_test(test_session SERIAL SOURCES test_session.cpp
    DEPS tether_explorer_lib nlohmann_json::nlohmann_json)
  add_dependencies(test_session tether-session tether-sim tether-base tether-explorer)
  tether_test(test_replay SERIAL SOURCES test_replay.cpp DEPS tether_common)
  add_dependencies(test_replay tether-base)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/experiments.cmake OPTIONAL)
