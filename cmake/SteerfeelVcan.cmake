# steerfeel_add_vcan_test(NAME <name> COMMAND <cmd> [args...] [TIMEOUT <s>]
#                         [ENVIRONMENT <VAR=value>...] [LABELS <label>...]
#                         [WORKING_DIRECTORY <dir>] [SMP <n>])
#
# Registers a ctest test that runs <cmd> through tools/vcan-vm, i.e. with the SocketCAN interface
# vcan0 up: directly when this kernel has vcan, else inside a qemu VM (docs/vcan-vm.md). The test
# gets the label `vcan` (plus LABELS) and RUN_SERIAL (a TCG VM keeps a core busy). COMMAND may
# use generator expressions ($<TARGET_FILE:x>). TIMEOUT (default 300 s) is passed to vcan-vm as
# --timeout (it covers the VM's boot, about 5 s); ctest's own TIMEOUT is 120 s longer, room for
# the one-time kernel download and initramfs build, so a hung command ends as vcan-vm's exit 124
# with a message rather than as a ctest kill. ENVIRONMENT is set for the test and passed into the
# VM (--env NAME for each entry); PATH, HOME, STEERFEEL_*, CTEST_*, GTEST_*, PYTHONPATH,
# LD_PRELOAD and *SAN_OPTIONS are passed anyway. SMP: the VM's CPUs (vcan-vm --smp; default 1):
# 2 for tests of several processes at once (they share one emulated CPU otherwise).
include_guard(GLOBAL)

# The harness script, for tests that call it themselves (e.g. vcan.exit_status). A cache
# variable, so it is visible in every directory, not only where this file was first included.
set(_steerfeel_vcan_vm "${CMAKE_CURRENT_LIST_DIR}/../tools/vcan-vm")
cmake_path(NORMAL_PATH _steerfeel_vcan_vm)
set(STEERFEEL_VCAN_VM "${_steerfeel_vcan_vm}" CACHE INTERNAL "tools/vcan-vm")
unset(_steerfeel_vcan_vm)

function(steerfeel_add_vcan_test)
  cmake_parse_arguments(PARSE_ARGV 0 ARG "" "NAME;TIMEOUT;WORKING_DIRECTORY;SMP"
                        "COMMAND;ENVIRONMENT;LABELS")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "steerfeel_add_vcan_test: unknown arguments: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_NAME)
    message(FATAL_ERROR "steerfeel_add_vcan_test: NAME is required")
  endif()
  if(NOT ARG_COMMAND)
    message(FATAL_ERROR "steerfeel_add_vcan_test(${ARG_NAME}): COMMAND is required")
  endif()
  if(NOT DEFINED ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  if(NOT ARG_TIMEOUT MATCHES "^[0-9]+$" OR ARG_TIMEOUT EQUAL 0)
    message(FATAL_ERROR "steerfeel_add_vcan_test(${ARG_NAME}): TIMEOUT ${ARG_TIMEOUT}: "
                        "expected a positive whole number of seconds")
  endif()
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  endif()

  set(env_args)
  foreach(entry IN LISTS ARG_ENVIRONMENT)
    if(NOT entry MATCHES "^([A-Za-z_][A-Za-z0-9_]*)=")
      message(FATAL_ERROR "steerfeel_add_vcan_test(${ARG_NAME}): ENVIRONMENT entry '${entry}': "
                          "expected NAME=value")
    endif()
    list(APPEND env_args --env "${CMAKE_MATCH_1}")
  endforeach()

  set(smp_args)
  if(ARG_SMP)
    set(smp_args --smp ${ARG_SMP})
  endif()
  add_test(NAME ${ARG_NAME}
           COMMAND "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../tools/vcan-vm" --timeout ${ARG_TIMEOUT}
                   ${smp_args} ${env_args} -- ${ARG_COMMAND}
           WORKING_DIRECTORY "${ARG_WORKING_DIRECTORY}")
  math(EXPR ctest_timeout "${ARG_TIMEOUT} + 120")
  set(labels vcan ${ARG_LABELS})
  list(REMOVE_DUPLICATES labels)
  set_tests_properties(${ARG_NAME} PROPERTIES
    LABELS "${labels}"
    RUN_SERIAL TRUE
    TIMEOUT ${ctest_timeout})
  if(ARG_ENVIRONMENT)
    set_tests_properties(${ARG_NAME} PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
endfunction()
