# steerfeel_can_safety: the CAN gateway's safety stage (include/steerfeel/can/safety.h,
# docs/can-safety.md). Pure logic, no dependency beyond the standard library.
add_library(steerfeel_can_safety STATIC ${CMAKE_CURRENT_LIST_DIR}/safety.cc)
target_include_directories(steerfeel_can_safety PUBLIC
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(steerfeel_can_safety PRIVATE steerfeel_options)
