# SocketCAN transport and candump log format (integrator-owned part of src/can).
add_library(steerfeel_can STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/socketcan.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/candump_log.cc)
target_include_directories(steerfeel_can PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(steerfeel_can PRIVATE steerfeel_options)
