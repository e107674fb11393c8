# steerfeel-spy and tools/lcm-spy end to end (Python drives the real executables; LCM traffic
# only through LCM's TCP hub on 127.0.0.1 or in-process memq://, never udpm multicast).
# Included from test/lcm/CMakeLists.txt.
add_test(NAME lcm.spy_cli
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/spy_cli_test.py"
          $<TARGET_FILE:steerfeel-spy> "${PROJECT_SOURCE_DIR}")
set_tests_properties(lcm.spy_cli PROPERTIES
  LABELS "lcm;apps"
  TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH};STEERFEEL_LCM_PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH};STEERFEEL_LCM_CORE_JAR=${STEERFEEL_LCM_CORE_JAR};STEERFEEL_LCM_TYPES_JAR=${STEERFEEL_LCM_JAR}")
