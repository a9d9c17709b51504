tether_test(test_relay SOURCES test_faulty_link.cpp test_fault_params.cpp test_echo_filter.cpp
  test_hostile_traffic.cpp DEPS tether_relay)
# tether-relay between two udpm buses: counts, loss statistics, no loops.
tether_test(test_relay_process SOURCES test_relay_process.cpp DEPS tether_common
  nlohmann_json::nlohmann_json LABELS process)
add_dependencies(test_relay_process tether-relay)
