# Rules of the architecture checked on the built programs and the sources.
tether_test(test_architecture SOURCES test_robots_without_simulator.cpp LABELS unit)
add_dependencies(test_architecture tether-base tether-explorer tether-localize tether-learn
                 tether-map-features tether-sim)
