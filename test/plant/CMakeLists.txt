# One GoogleTest executable per *_test.cc file in this folder.
file(GLOB STEERFEEL_PLANT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(src ${STEERFEEL_PLANT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(plant_${name} ${src})
  target_include_directories(plant_${name} PRIVATE ${PROJECT_SOURCE_DIR}/test)
  target_compile_definitions(plant_${name} PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(plant_${name} PRIVATE steerfeel_plant steerfeel_config GTest::gtest_main
                        steerfeel_options)
  if(name STREQUAL "ode_vehicle_test")  # counts ODE's allocations (dSetAllocHandler)
    target_link_libraries(plant_${name} PRIVATE PkgConfig::ODE)
  endif()
  gtest_discover_tests(plant_${name} TEST_PREFIX "plant." DISCOVERY_TIMEOUT 60)
endforeach()
