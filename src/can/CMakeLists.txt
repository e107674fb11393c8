# can: the CAN side of the HIL chain (DESIGN.md layer "can"): the codec generated from the CAN
# database (config/can/steerfeel_rig.dbc) with its E2E protection, the gateway's safety stage,
# and the SocketCAN transport. Knows frames and physical values; no LCM, no plant.
include(${CMAKE_CURRENT_SOURCE_DIR}/codec.cmake OPTIONAL)      # steerfeel_can_codec
include(${CMAKE_CURRENT_SOURCE_DIR}/safety.cmake OPTIONAL)     # steerfeel_can_safety
include(${CMAKE_CURRENT_SOURCE_DIR}/transport.cmake OPTIONAL)  # steerfeel_can (transport, logs)
