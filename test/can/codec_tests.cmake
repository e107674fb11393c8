# The CAN codec (steerfeel_can_codec): E2E, the generated codec's C++ wrapper, the rig adapter;
# an independent check against python cantools; the DBC's E2E conventions; the bus load.
# include()d from test/can/CMakeLists.txt.

add_executable(can_codec_test ${CMAKE_CURRENT_LIST_DIR}/codec_test.cc)
target_link_libraries(can_codec_test PRIVATE steerfeel_can_codec GTest::gtest_main
                      steerfeel_options)
gtest_discover_tests(can_codec_test TEST_PREFIX "can." DISCOVERY_TIMEOUT 60)

# Encodes/decodes lines of physical values read from stdin (test/can/codec_independent_test.py).
add_executable(can_codec_dump ${CMAKE_CURRENT_LIST_DIR}/codec_dump.cc)
target_link_libraries(can_codec_dump PRIVATE steerfeel_can_codec steerfeel_options)

set(_steerfeel_can_dbc ${PROJECT_SOURCE_DIR}/config/can/steerfeel_rig.dbc)
add_test(NAME can.codec_independent
  COMMAND "${STEERFEEL_PYTHON}" ${CMAKE_CURRENT_LIST_DIR}/codec_independent_test.py
          $<TARGET_FILE:can_codec_dump> ${_steerfeel_can_dbc})
add_test(NAME can.dbc_lint
  COMMAND "${STEERFEEL_PYTHON}" ${CMAKE_CURRENT_LIST_DIR}/dbc_lint_test.py ${_steerfeel_can_dbc})
add_test(NAME can.busload
  COMMAND "${STEERFEEL_PYTHON}" ${CMAKE_CURRENT_LIST_DIR}/dbc_busload_test.py
          ${PROJECT_SOURCE_DIR}/tools/can_busload.py ${_steerfeel_can_dbc})
set_tests_properties(can.codec_independent can.dbc_lint can.busload PROPERTIES
                     LABELS "can;python" TIMEOUT 120)
