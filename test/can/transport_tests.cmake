# candump log format (host) and the SocketCAN transport (vcan: through tools/vcan-vm).
add_executable(can_candump_log_test ${CMAKE_CURRENT_SOURCE_DIR}/candump_log_test.cc)
target_link_libraries(can_candump_log_test PRIVATE steerfeel_can GTest::gtest_main steerfeel_options)
gtest_discover_tests(can_candump_log_test TEST_PREFIX "can." DISCOVERY_TIMEOUT 60)

add_executable(can_socketcan_test ${CMAKE_CURRENT_SOURCE_DIR}/socketcan_test.cc)
target_link_libraries(can_socketcan_test PRIVATE steerfeel_can GTest::gtest_main steerfeel_options)
# A peer for can-utils: sends the frames given as candump frame strings, or prints the frames it
# receives as candump lines (test/can/transport_peer_test.py compares both ways with can-utils).
add_executable(can_transport_peer ${CMAKE_CURRENT_SOURCE_DIR}/transport_peer.cc)
target_link_libraries(can_transport_peer PRIVATE steerfeel_can steerfeel_options)

if(COMMAND steerfeel_add_vcan_test)
  steerfeel_add_vcan_test(NAME vcan.socketcan COMMAND $<TARGET_FILE:can_socketcan_test>
                          TIMEOUT 600)
  steerfeel_add_vcan_test(NAME vcan.transport_can_utils
    COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/transport_peer_test.py"
            $<TARGET_FILE:can_transport_peer> TIMEOUT 600)
endif()

# The gateway's core on a clock passed in (host).
add_executable(can_gateway_core_test ${CMAKE_CURRENT_SOURCE_DIR}/gateway_core_test.cc)
target_link_libraries(can_gateway_core_test PRIVATE steerfeel_can_gateway_lib GTest::gtest_main
                      steerfeel_options)
gtest_discover_tests(can_gateway_core_test TEST_PREFIX "can." DISCOVERY_TIMEOUT 60)

# The virtual actuators (apps/virtual_actuators.cc) on a clock passed in (host).
add_executable(can_virtual_actuators_test ${CMAKE_CURRENT_SOURCE_DIR}/virtual_actuators_test.cc)
target_compile_definitions(can_virtual_actuators_test PRIVATE
                           STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(can_virtual_actuators_test PRIVATE steerfeel_virtual_actuators
                      GTest::gtest_main steerfeel_options)
gtest_discover_tests(can_virtual_actuators_test TEST_PREFIX "can." DISCOVERY_TIMEOUT 60)

if(COMMAND steerfeel_add_vcan_test)
  # The gateway on vcan with LCM (udpm on the VM's loopback), cantools-made status frames,
  # cansend's foreign/bad frames and candump's recording (left in test/can/gateway-out/).
  steerfeel_add_vcan_test(NAME vcan.gateway
    COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/gateway_test.py"
            $<TARGET_FILE:steerfeel-can-gateway> "${STEERFEEL_CAN_DBC}"
            "${CMAKE_CURRENT_BINARY_DIR}/gateway-out"
    ENVIRONMENT "STEERFEEL_LCM_PYTHONPATH=${STEERFEEL_LCM_PYTHONPATH}"
    TIMEOUT 600 SMP 2 LABELS "can;apps")
endif()

# steerfeel-replay on a candump log made with python cantools (host).
add_test(NAME can.replay_candump
  COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/replay_candump_test.py"
          $<TARGET_FILE:steerfeel-replay> "${STEERFEEL_CAN_DBC}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(can.replay_candump PROPERTIES LABELS "can;apps" TIMEOUT 300)
