# Python tool tests (ctest): the unittests of tools/tests, run with the tools venv
# (created by tools/setup.sh from tools/requirements.txt).
if(NOT EXISTS "${STEERFEEL_PYTHON}")
  message(STATUS "tools_python: ${STEERFEEL_PYTHON} not found yet (run tools/setup.sh)")
endif()
add_test(NAME tools_python
  COMMAND "${STEERFEEL_PYTHON}" -m unittest discover -s "${PROJECT_SOURCE_DIR}/tools/tests" -v
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(tools_python PROPERTIES LABELS tools TIMEOUT 600 ENVIRONMENT "MPLBACKEND=Agg")
