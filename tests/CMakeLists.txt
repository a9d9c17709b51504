add_library(tether_test_main STATIC test_main.cpp shared_data.cpp)
target_link_libraries(tether_test_main PUBLIC Catch2::Catch2)
target_include_directories(tether_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(tether_test_main PRIVATE TETHER_SHARED_DATA="${TETHER_SHARED_DATA}")

foreach(module architecture fuzz common occupancy sim calibration tracker planner fusion landmarks learning localization features datasets relay base_robot explorer_robot logtool session experiments viewer property)
  add_subdirectory(${module})
endforeach()
