# version: the project version and the git commit/dirty flag of the build (steerfeel/version.h).
# The git part is a source generated on every build by cmake/git_info.cmake; it is rewritten
# (and so recompiled) only when the commit or the dirty flag changes. Builds without git or from
# a tarball work and report the commit as unknown.
find_package(Git QUIET)
set(STEERFEEL_GIT_INFO_CC ${CMAKE_CURRENT_BINARY_DIR}/git_info.cc)
add_custom_target(steerfeel_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${STEERFEEL_GIT_INFO_CC}
          -DGIT_EXECUTABLE=${GIT_EXECUTABLE} -P ${PROJECT_SOURCE_DIR}/cmake/git_info.cmake
  BYPRODUCTS ${STEERFEEL_GIT_INFO_CC}
  VERBATIM)

add_library(steerfeel_version version.cc ${STEERFEEL_GIT_INFO_CC})
add_library(steerfeel::version ALIAS steerfeel_version)
add_dependencies(steerfeel_version steerfeel_git_info)
set_target_properties(steerfeel_version PROPERTIES EXPORT_NAME version
                      OUTPUT_NAME steerfeel_version)
target_compile_definitions(steerfeel_version PRIVATE STEERFEEL_VERSION="${PROJECT_VERSION}")
target_include_directories(steerfeel_version PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(steerfeel_version PRIVATE steerfeel_options)
install(TARGETS steerfeel_version EXPORT steerfeelTargets)
