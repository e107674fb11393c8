# control: the ECU side — the generator and the ECU's sensor mapping. Depends on feel only.
file(GLOB STEERFEEL_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(steerfeel_control ${STEERFEEL_CONTROL_SOURCES})
add_library(steerfeel::control ALIAS steerfeel_control)
set_target_properties(steerfeel_control PROPERTIES EXPORT_NAME control OUTPUT_NAME steerfeel_control)
target_include_directories(steerfeel_control PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(steerfeel_control PUBLIC steerfeel_feel PRIVATE steerfeel_options)
install(TARGETS steerfeel_control EXPORT steerfeelTargets)
