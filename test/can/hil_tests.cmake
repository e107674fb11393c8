# The complete HIL chain without hardware, inside tools/vcan-vm on 2 CPUs: plant node (vehicle
# only) + feel node + CAN gateway + virtual actuators run a thesis scenario; its expectations
# are checked on what came back over the bus. --time-scale 10: the emulated CPU cannot hold
# the 1 ms cadence (docs/can.md, "The HIL chain in CI").
if(COMMAND steerfeel_add_vcan_test)
  set(STEERFEEL_HIL_SCALE 10)
  foreach(sc velocity_limiter_safe)
    steerfeel_add_vcan_test(NAME vcan.hil_chain.${sc}
      COMMAND "${STEERFEEL_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/hil_chain_test.py"
              $<TARGET_FILE:steerfeel-feel-node> $<TARGET_FILE:steerfeel-plant-node>
              $<TARGET_FILE:steerfeel-can-gateway> $<TARGET_FILE:steerfeel-can-actuators>
              "${PROJECT_SOURCE_DIR}/scenarios/thesis/${sc}.yaml"
              "${CMAKE_CURRENT_BINARY_DIR}/hil-out" ${STEERFEEL_HIL_SCALE}
      TIMEOUT 900 SMP 2 LABELS "can;apps;hil")
  endforeach()
endif()
