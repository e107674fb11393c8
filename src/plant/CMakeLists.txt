# plant: rig (column, gearbox, FFb actuator, rack), vehicle, tyres, drivers. Eigen; ODE for the
# full vehicle (ode_vehicle.cc), linked privately: no ODE header is in a public one.
file(GLOB STEERFEEL_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(steerfeel_plant ${STEERFEEL_PLANT_SOURCES})
add_library(steerfeel::plant ALIAS steerfeel_plant)
set_target_properties(steerfeel_plant PROPERTIES EXPORT_NAME plant OUTPUT_NAME steerfeel_plant
                      LINKER_LANGUAGE CXX)
target_include_directories(steerfeel_plant PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(steerfeel_plant PUBLIC Eigen3::Eigen PRIVATE PkgConfig::ODE steerfeel_options)
install(TARGETS steerfeel_plant EXPORT steerfeelTargets)
