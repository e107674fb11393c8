# One GoogleTest executable per *_test.cc file in this folder.
file(GLOB STEERFEEL_CONFIG_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${STEERFEEL_CONFIG_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(config_${name} ${src})
  target_include_directories(config_${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(config_${name} PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(config_${name} PRIVATE steerfeel_config GTest::gtest_main
                        steerfeel_options)
  gtest_discover_tests(config_${name} TEST_PREFIX "config." DISCOVERY_TIMEOUT 60)
endforeach()
