# tether-log: reading, cutting, filtering and checking LCM logs (through common's log reader).
tether_library(logtool
  SOURCES message_fingerprints.cpp log_progress.cpp log_summary.cpp log_copy.cpp log_check.cpp
  DEPS tether_common tether_relay tether_explorer_lib nlohmann_json::nlohmann_json)
tether_program(tether-log SOURCES tether_log_main.cpp DEPS tether_logtool CLI11::CLI11)
