# steerfeel-plant-node --vehicle-only (HIL) against a Python stand-in for the CAN gateway and the
# feel node, over LCM's TCP hub (test/lcm/lcm_hub.py). include()d from test/lcm/CMakeLists.txt,
# after STEERFEEL_LCM_TEST_ENV is set.
add_test(NAME lcm.vehicle_only
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/vehicle_only_test.py"
          $<TARGET_FILE:steerfeel-plant-node> $<TARGET_FILE:steerfeel-feel-node> "${PROJECT_SOURCE_DIR}")
set_tests_properties(lcm.vehicle_only PROPERTIES ENVIRONMENT "${STEERFEEL_LCM_TEST_ENV}" TIMEOUT 300
                     LABELS "lcm;apps" RUN_SERIAL TRUE)

# lcmio::VehicleOnlyLink over memq:// in one process (GoogleTest), with FeelNode for the chain.
add_executable(lcm_vehicle_only_link_test ${CMAKE_CURRENT_LIST_DIR}/vehicle_only_link_test.cc)
target_compile_definitions(lcm_vehicle_only_link_test PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lcm_vehicle_only_link_test PRIVATE steerfeel_lcm steerfeel_config
                      GTest::gtest_main steerfeel_options)
gtest_discover_tests(lcm_vehicle_only_link_test TEST_PREFIX "lcm." DISCOVERY_TIMEOUT 60)
