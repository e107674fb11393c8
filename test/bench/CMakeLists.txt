# Google Benchmark targets (not tests): run them by hand, see README "Performance".
add_executable(bench_feel feel_bench.cc)
target_link_libraries(bench_feel PRIVATE steerfeel_feel benchmark::benchmark steerfeel_options)

add_executable(bench_sim sim_bench.cc)
target_link_libraries(bench_sim PRIVATE steerfeel_sim benchmark::benchmark steerfeel_options)
target_compile_definitions(bench_sim PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_record record_bench.cc)
target_link_libraries(bench_record PRIVATE steerfeel_sim benchmark::benchmark steerfeel_options)
target_compile_definitions(bench_record PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_ode ode_bench.cc)
target_link_libraries(bench_ode PRIVATE steerfeel_sim benchmark::benchmark steerfeel_options)
target_compile_definitions(bench_ode PRIVATE STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Not a Google Benchmark: a program that starts LCM's Java hub and the nodes itself (README
# "Performance", "LCM round trip"). A bench, not a test: no add_test.
add_executable(bench_lcm_roundtrip lcm_roundtrip_bench.cc)
target_link_libraries(bench_lcm_roundtrip PRIVATE steerfeel_lcm steerfeel_config CLI11::CLI11
                      nlohmann_json::nlohmann_json steerfeel_options)
target_compile_definitions(bench_lcm_roundtrip PRIVATE
  STEERFEEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEERFEEL_TCP_NODELAY_SO="$<TARGET_FILE:steerfeel_tcp_nodelay>"
  STEERFEEL_FEEL_NODE="$<TARGET_FILE:steerfeel-feel-node>"
  STEERFEEL_PLANT_NODE="$<TARGET_FILE:steerfeel-plant-node>")
add_dependencies(bench_lcm_roundtrip steerfeel_tcp_nodelay steerfeel-feel-node steerfeel-plant-node)

# Not a Google Benchmark: the CAN gateway's command -> frame latency; needs a CAN interface, so
# it runs through tools/vcan-vm (README "Performance", "CAN gateway").
add_executable(bench_can_gateway can_gateway_bench.cc)
target_link_libraries(bench_can_gateway PRIVATE steerfeel_lcm steerfeel_can steerfeel_can_codec
                      CLI11::CLI11 steerfeel_options)
add_dependencies(bench_can_gateway steerfeel-can-gateway)
