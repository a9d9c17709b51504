file(GLOB localization_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
tether_test(test_localization SOURCES ${localization_test_sources}
  DEPS tether_localization tether_learning tether_sim)
