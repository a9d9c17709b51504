tether_test(test_logtool SOURCES test_tether_log.cpp
  DEPS tether_logtool tether_explorer_lib nlohmann_json::nlohmann_json)
add_dependencies(test_logtool tether-log)
