# LCM message types (package steerfeel): lcm-gen makes the C++ headers (target
# steerfeel_lcmtypes), the Python modules (for tools/ and the tests: STEERFEEL_LCM_PYTHONPATH)
# and, when a JDK is present, the Java classes in steerfeel_lcmtypes.jar for lcm-spy
# (tools/lcm-spy). LCM 1.3.1 ships no CMake package: pkg-config finds the library, lcm-gen is
# run from add_custom_command.
file(GLOB STEERFEEL_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
list(SORT STEERFEEL_LCM_TYPES)
find_program(LCM_GEN lcm-gen REQUIRED)

set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(py_dir ${CMAKE_CURRENT_BINARY_DIR}/python)
set(cpp_headers)
set(py_modules ${py_dir}/steerfeel/__init__.py)
foreach(lcm_file ${STEERFEEL_LCM_TYPES})
  get_filename_component(type ${lcm_file} NAME_WE)
  list(APPEND cpp_headers ${cpp_dir}/steerfeel/${type}.hpp)
  list(APPEND py_modules ${py_dir}/steerfeel/${type}.py)
endforeach()

add_custom_command(OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${cpp_dir} ${STEERFEEL_LCM_TYPES}
  DEPENDS ${STEERFEEL_LCM_TYPES}
  COMMENT "lcm-gen --cpp lcmtypes/*.lcm" VERBATIM)
add_custom_command(OUTPUT ${py_modules}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${py_dir}/steerfeel
  COMMAND ${LCM_GEN} --python --ppath ${py_dir} ${STEERFEEL_LCM_TYPES}
  DEPENDS ${STEERFEEL_LCM_TYPES}
  COMMENT "lcm-gen --python lcmtypes/*.lcm" VERBATIM)
add_custom_target(steerfeel_lcmtypes_gen ALL DEPENDS ${cpp_headers} ${py_modules})

add_library(steerfeel_lcmtypes INTERFACE)
add_dependencies(steerfeel_lcmtypes steerfeel_lcmtypes_gen)
target_include_directories(steerfeel_lcmtypes INTERFACE $<BUILD_INTERFACE:${cpp_dir}>)
target_link_libraries(steerfeel_lcmtypes INTERFACE PkgConfig::LCM)
set(STEERFEEL_LCM_PYTHONPATH ${py_dir} CACHE INTERNAL "lcm-gen's Python modules of lcmtypes/")

# Java classes for lcm-spy, when a JDK is present.
find_package(Java COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java NO_DEFAULT_PATH)
if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(java_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(jar ${CMAKE_CURRENT_BINARY_DIR}/steerfeel_lcmtypes.jar)
  add_custom_command(OUTPUT ${jar}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir}
    COMMAND ${LCM_GEN} --java --jpath ${java_dir}/src ${STEERFEEL_LCM_TYPES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir}/classes
    COMMAND sh -c "${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${java_dir}/classes ${java_dir}/src/steerfeel/*.java"
    COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${java_dir}/classes .
    DEPENDS ${STEERFEEL_LCM_TYPES}
    COMMENT "lcm-gen --java + javac: steerfeel_lcmtypes.jar (lcm-spy)" VERBATIM)
  add_custom_target(steerfeel_lcmtypes_jar ALL DEPENDS ${jar})
  set(STEERFEEL_LCM_JAR ${jar} CACHE INTERNAL "the Java types for lcm-spy")
  install(FILES ${jar} DESTINATION ${CMAKE_INSTALL_DATADIR}/steerfeel/java)
else()
  message(STATUS "steerfeel: no JDK or lcm.jar: steerfeel_lcmtypes.jar (lcm-spy) not built")
  set(STEERFEEL_LCM_JAR "" CACHE INTERNAL "the Java types for lcm-spy")
endif()
set(STEERFEEL_LCM_CORE_JAR "${LCM_JAR}" CACHE INTERNAL "LCM's own lcm.jar (TCP hub, lcm-spy)")
# The generated C++ headers go beside include/steerfeel (include/steerfeel/lcm/*.h include them).
install(DIRECTORY ${cpp_dir}/steerfeel DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
