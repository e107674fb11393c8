# lcm: the LCM transport of the seams (messages <-> frames, event logs, the plant side's LCM
# link, the feel node). Depends on sim (the Link interface) and the generated message types.
file(GLOB STEERFEEL_LCM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(steerfeel_lcm STATIC ${STEERFEEL_LCM_SOURCES})
target_include_directories(steerfeel_lcm PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(steerfeel_lcm PUBLIC steerfeel_sim steerfeel_control steerfeel_lcmtypes
                      PRIVATE steerfeel_options)

# The LD_PRELOAD shim that gives LCM's Java TCP hub TCP_NODELAY (tools/lcm-hub; why: in the file).
enable_language(C)
add_library(steerfeel_tcp_nodelay SHARED hub/tcp_nodelay_preload.c)
target_link_libraries(steerfeel_tcp_nodelay PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(steerfeel_tcp_nodelay PROPERTIES C_STANDARD 11)
install(TARGETS steerfeel_tcp_nodelay LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/steerfeel)
