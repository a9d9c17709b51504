cmake_minimum_required(VERSION 3.16)
project(tether VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# Warnings apply to project code only; third-party headers are included as SYSTEM.
set(TETHER_WARNINGS -Wall -Wextra)
# CI builds with warnings as errors (.ci/run); a user's newer compiler may warn where ours did not.
option(TETHER_WERROR "Treat compiler warnings as errors" OFF)
if(TETHER_WERROR)
  list(APPEND TETHER_WARNINGS -Werror)
endif()

# The libFuzzer harnesses of tests/fuzz (scripts/fuzz): clang only, every library they link
# instrumented for coverage and checked by AddressSanitizer and UndefinedBehaviorSanitizer, and
# nothing else of the project configured (tests/fuzz/fuzz_libraries.cmake).
option(TETHER_FUZZ "Build only the fuzz harnesses (tests/fuzz) and the libraries they need" OFF)
if(TETHER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TETHER_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(LCM REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs highgui videoio calib3d)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# Debian ships both the C and the C++ NLopt packages; either provides nlopt.hpp.
find_package(NLopt REQUIRED)
add_library(tether_nlopt INTERFACE)
if(TARGET NLopt::nlopt_cxx)
  target_link_libraries(tether_nlopt INTERFACE NLopt::nlopt_cxx)
else()
  target_link_libraries(tether_nlopt INTERFACE NLopt::nlopt)
endif()
if(NOT TETHER_FUZZ)
  find_package(Catch2 2 REQUIRED)
  find_package(Java COMPONENTS Development)
endif()

# Where the shared real-data folder is expected (relative to the repository root).
set(TETHER_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH "Real datasets")
set(TETHER_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

include(TetherModule)
enable_testing()
include(CTest)

add_subdirectory(lcmtypes)
if(TETHER_FUZZ)
  add_subdirectory(tests/fuzz)  # with the parts of the modules it needs
  return()
endif()
add_subdirectory(common)
add_subdirectory(occupancy)
include(Catch)
foreach(module sim calibration tracker planner fusion landmarks localization learning features datasets relay base_robot explorer_robot logtool session experiments viewer property bench)
  add_subdirectory(${module})
endforeach()
add_subdirectory(tests)
