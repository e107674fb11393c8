# sim: fixed-step engine, scenarios, metrics, recording. feel + plant + config (yaml-cpp).
file(GLOB STEERFEEL_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(steerfeel_sim ${STEERFEEL_SIM_SOURCES})
add_library(steerfeel::sim ALIAS steerfeel_sim)
set_target_properties(steerfeel_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME steerfeel_sim)
target_include_directories(steerfeel_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# nlohmann-json (summary.json) is header-only and used only inside, so an installed steerfeel
# does not need it.
target_link_libraries(steerfeel_sim PUBLIC steerfeel_feel steerfeel_control steerfeel_plant
                      steerfeel_config steerfeel_version
                      Threads::Threads
                      PRIVATE steerfeel_options $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
install(TARGETS steerfeel_sim EXPORT steerfeelTargets)
