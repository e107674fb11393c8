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
