# Tests of the single-image localizer (landmarks/localization.cmake); included by
# tests/landmarks/CMakeLists.txt.
file(GLOB localization_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_local*.cpp)
tether_test(test_localization SOURCES ${localization_test_sources}
  DEPS tether_landmarks tether_sim)
