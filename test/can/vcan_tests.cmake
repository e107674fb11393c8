# vcan: the tools/vcan-vm harness (docs/vcan-vm.md). Each test boots a qemu VM (about 5 s) when
# this kernel has no vcan; all are labelled `vcan` and RUN_SERIAL.
include(${PROJECT_SOURCE_DIR}/cmake/SteerfeelVcan.cmake)

# vcan0 is a vcan link and UP; cansend 123#DEADBEEF is seen by candump -L; vcan1 can be added.
steerfeel_add_vcan_test(NAME vcan.smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_smoke.sh
  TIMEOUT 120)

# The harness itself: the command's exit status (3) and its stdout/stderr come back unchanged.
add_test(NAME vcan.exit_status
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_exit_status.sh ${STEERFEEL_VCAN_VM})
set_tests_properties(vcan.exit_status PROPERTIES LABELS vcan RUN_SERIAL TRUE TIMEOUT 300)
