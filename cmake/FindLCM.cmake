# Finds Debian's LCM 1.3.1, which ships a pkg-config file but no CMake package.
# Provides the imported target lcm::lcm, LCM_GEN_EXECUTABLE and LCM_JAR.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PC_LCM QUIET lcm)
endif()

find_path(LCM_INCLUDE_DIR lcm/lcm-cpp.hpp HINTS ${PC_LCM_INCLUDE_DIRS})
find_library(LCM_LIBRARY NAMES lcm HINTS ${PC_LCM_LIBRARY_DIRS})
find_program(LCM_GEN_EXECUTABLE lcm-gen)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
# lcm.h includes glib headers through its pkg-config file's cflags.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM_GLIB QUIET glib-2.0)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(LCM REQUIRED_VARS LCM_LIBRARY LCM_INCLUDE_DIR LCM_GEN_EXECUTABLE)

if(LCM_FOUND AND NOT TARGET lcm::lcm)
  add_library(lcm::lcm UNKNOWN IMPORTED)
  set_target_properties(lcm::lcm PROPERTIES
    IMPORTED_LOCATION "${LCM_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR};${LCM_GLIB_INCLUDE_DIRS}")
endif()
mark_as_advanced(LCM_INCLUDE_DIR LCM_LIBRARY LCM_GEN_EXECUTABLE LCM_JAR)
