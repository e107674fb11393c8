# steerfeel-plant-node --vehicle-only (HIL) against a Python stand-in for the CAN gateway and the
# feel node, over LCM's TCP hub (test/lcm/lcm_hub.py). include()d from test/lcm/CMakeLists.txt,
# after STEERFEEL_LCM_TEST_ENV is set.
add_test(NAME lcm.vehicle_only
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/vehicle_only_test.py"
          $<TARGET_FILE:steerfeel-plant-node> $<TARGET_FILE:steerfeel-feel-node> "${PROJECT_SOURCE_DIR}")
set_tests_properties(lcm.vehicle_only PROPERTIES ENVIRONMENT "${STEERFEEL_LCM_TEST_ENV}" TIMEOUT 300
                     LABELS "lcm;apps" RUN_SERIAL TRUE)
