# The LCM log of steerfeel-sim --lcm-log, its independent decoder (tools/lcm_decode.py) and
# steerfeel-replay. include()d from test/lcm/CMakeLists.txt.

# EventLogWriter/Reader and LoggingLink (GoogleTest; also LCM's own lcm::LogFile reader).
add_executable(lcm_event_log_test ${CMAKE_CURRENT_LIST_DIR}/event_log_test.cc)
target_link_libraries(lcm_event_log_test PRIVATE steerfeel_lcm GTest::gtest_main steerfeel_options)
gtest_discover_tests(lcm_event_log_test TEST_PREFIX "lcm." DISCOVERY_TIMEOUT 60)

# LCM's C library reads a log to the end (what lcm-logplayer does, without any network).
add_executable(lcm_logfile_count ${CMAKE_CURRENT_LIST_DIR}/lcm_logfile_count.cc)
target_link_libraries(lcm_logfile_count PRIVATE steerfeel_lcmtypes steerfeel_options)

add_test(NAME lcm.log_decode
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/log_decode_test.py"
          $<TARGET_FILE:steerfeel-sim> $<TARGET_FILE:lcm_logfile_count> "${PROJECT_SOURCE_DIR}")
set_tests_properties(lcm.log_decode PROPERTIES
  ENVIRONMENT "PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH};STEERFEEL_LCM_PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH};MPLBACKEND=Agg"
  TIMEOUT 300)

add_test(NAME lcm.replay_cli
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/replay_cli_test.py"
          $<TARGET_FILE:steerfeel-replay> $<TARGET_FILE:steerfeel-sim> "${PROJECT_SOURCE_DIR}")
set_tests_properties(lcm.replay_cli PROPERTIES
  ENVIRONMENT "PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH};MPLBACKEND=Agg" TIMEOUT 600)
