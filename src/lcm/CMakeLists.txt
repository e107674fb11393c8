# lcm: the LCM transport of the seams (messages <-> frames, event logs, the plant side's LCM
# link, the feel node). Depends on sim (the Link interface) and the generated message types.
file(GLOB STEERFEEL_LCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(steerfeel_lcm STATIC ${STEERFEEL_LCM_SOURCES})
target_include_directories(steerfeel_lcm PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(steerfeel_lcm PUBLIC steerfeel_sim steerfeel_control steerfeel_lcmtypes
                      PRIVATE steerfeel_options)
