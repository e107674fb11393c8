# SocketCAN transport and candump log format (integrator-owned part of src/can).
add_library(steerfeel_can STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/socketcan.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/candump_log.cc)
target_include_directories(steerfeel_can PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(steerfeel_can PRIVATE steerfeel_options)

# The gateway's core (codec + safety stage + frames; no LCM): src/can/gateway.cc.
add_library(steerfeel_can_gateway_lib STATIC ${CMAKE_CURRENT_SOURCE_DIR}/gateway.cc)
target_link_libraries(steerfeel_can_gateway_lib PUBLIC steerfeel_can steerfeel_can_codec
                      steerfeel_can_safety steerfeel_control PRIVATE steerfeel_options)
