# Benchmarks print figures; they never assert on time (the machines are shared and noisy). Each
# has a short smoke run under ctest (label benchmark) that keeps it building and running; its
# figure is printed, not judged, but a benchmark that reports an error fails.
find_package(benchmark REQUIRED)

# ep_add_benchmark(NAME <target> SOURCE <file> LIBRARIES <targets...> SMOKE <arguments...>)
function(ep_add_benchmark)
  cmake_parse_arguments(BENCH "" "NAME;SOURCE" "LIBRARIES;SMOKE" ${ARGN})
  add_executable(${BENCH_NAME} ${BENCH_SOURCE})
  target_link_libraries(${BENCH_NAME} PRIVATE ${BENCH_LIBRARIES} ep_warnings)
  target_include_directories(${BENCH_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${BENCH_NAME} PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  string(REPLACE "_benchmark" "" short_name ${BENCH_NAME})
  add_test(NAME benchmark.${short_name}.smoke COMMAND ${BENCH_NAME} ${BENCH_SMOKE})
  # Google Benchmark prints "ERROR OCCURRED" for a benchmark that reported an error and still
  # exits 0: such a run must fail, or a broken benchmark would keep printing a figure.
  set_tests_properties(benchmark.${short_name}.smoke PROPERTIES LABELS benchmark
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endfunction()

ep_add_benchmark(NAME episode_overhead_benchmark SOURCE episode_overhead_benchmark.cpp
                 LIBRARIES ep::host_sim benchmark::benchmark
                 SMOKE --benchmark_min_time=0.05 --repetitions=1)
ep_add_benchmark(NAME training_throughput_benchmark SOURCE training_throughput_benchmark.cpp
                 LIBRARIES ep::host_train SMOKE --generations=1)
ep_add_benchmark(NAME episode_profile SOURCE episode_profile.cpp
                 LIBRARIES ep::host_train SMOKE --robots=1 --control-steps=100)
ep_add_benchmark(NAME render_benchmark SOURCE render_benchmark.cpp
                 LIBRARIES ep::host_render benchmark::benchmark SMOKE --benchmark_min_time=0.05)
ep_add_benchmark(NAME fixed_controller_benchmark SOURCE fixed_controller_benchmark.cpp
                 LIBRARIES ep::host_export_checks benchmark::benchmark SMOKE --benchmark_min_time=0.05)
if(TARGET ep_firmware_linux)
  ep_add_benchmark(NAME firmware_tick_benchmark SOURCE firmware_tick_benchmark.cpp
                   LIBRARIES ep::host_export_checks ep::firmware_core benchmark::benchmark
                   SMOKE --benchmark_min_time=0.05)
  ep_add_benchmark(NAME firmware_loop_jitter SOURCE firmware_loop_jitter.cpp
                   LIBRARIES ep_firmware_linux SMOKE 1 200)
endif()
# Identify and re-tune hidden robots (docs/identification.md); runs the built `ep`.
if(TARGET ep_firmware_core AND TARGET ep_hil)
  ep_add_benchmark(NAME identification_benchmark SOURCE identification_benchmark.cpp
                   LIBRARIES ep::host_identify ep_hil ep::firmware_core
                   SMOKE --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/identification-smoke)
  target_compile_definitions(identification_benchmark PRIVATE EP_PROGRAM="$<TARGET_FILE:ep>")
  add_dependencies(identification_benchmark ep)
endif()
