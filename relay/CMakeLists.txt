# The fault-injection programs: the radio link (the fault model, no LCM, and tether-relay) and
# the hostile host (the hostile messages, no LCM, and tether-flood).
tether_library(relay
  SOURCES fault_params.cpp faulty_link.cpp echo_filter.cpp channel_types.cpp hostile_traffic.cpp
  DEPS tether_common)
# The hostile messages forge counts around the generated coders: gcc 12, inlining them, warns
# inside lcm_coretypes.h (as tests/common's forged-message tests).
set_source_files_properties(hostile_traffic.cpp channel_types.cpp PROPERTIES COMPILE_OPTIONS
                            "-Wno-array-bounds;-Wno-maybe-uninitialized")
tether_program(tether-relay SOURCES relay_main.cpp
  DEPS tether_relay tether_common CLI11::CLI11 nlohmann_json::nlohmann_json)
tether_program(tether-flood SOURCES flood_main.cpp
  DEPS tether_relay tether_common CLI11::CLI11 nlohmann_json::nlohmann_json)
