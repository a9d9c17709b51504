# C++ (and, with javac, a Java jar for lcm-spy) generated from the .lcm files at build time.
file(GLOB TETHER_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)

set(headers)
foreach(lcm_file ${TETHER_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  set(header ${gen_dir}/tether/${type_name}.hpp)
  add_custom_command(
    OUTPUT ${header}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${gen_dir} ${lcm_file}
    COMMAND ${CMAKE_COMMAND} -DHEADER=${header} -P ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.cmake
    DEPENDS ${lcm_file} ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.cmake
    COMMENT "lcm-gen ${type_name}"
    VERBATIM)
  list(APPEND headers ${header})
endforeach()
add_custom_target(tether_lcmtypes_gen DEPENDS ${headers})

add_library(tether_lcmtypes INTERFACE)
add_dependencies(tether_lcmtypes tether_lcmtypes_gen)
target_include_directories(tether_lcmtypes SYSTEM INTERFACE ${gen_dir})
target_link_libraries(tether_lcmtypes INTERFACE lcm::lcm)

if(Java_JAVAC_EXECUTABLE AND LCM_JAR)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(jar ${CMAKE_BINARY_DIR}/tether_lcmtypes.jar)
  add_custom_command(
    OUTPUT ${jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir}/classes
    COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${java_dir}/src ${TETHER_LCM_FILES}
    COMMAND ${CMAKE_COMMAND} -DSRC=${java_dir}/src -DOUT=${java_dir}/classes
            -DJAVAC=${Java_JAVAC_EXECUTABLE} -DCP=${LCM_JAR} -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_java.cmake
    COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${java_dir}/classes .
    DEPENDS ${TETHER_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/compile_java.cmake
    COMMENT "Java jar of the LCM types for lcm-spy"
    VERBATIM)
  add_custom_target(tether_lcmtypes_jar ALL DEPENDS ${jar})
else()
  message(STATUS "javac or lcm.jar not found: the lcm-spy types jar is not built")
endif()
