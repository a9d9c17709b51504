# The radio link: the fault model (no LCM) and the tether-relay process.
tether_library(relay
  SOURCES fault_params.cpp faulty_link.cpp echo_filter.cpp
  DEPS tether_common)
tether_program(tether-relay SOURCES relay_main.cpp
  DEPS tether_relay tether_common CLI11::CLI11 nlohmann_json::nlohmann_json)
