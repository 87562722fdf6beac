# Benchmarks print figures; they never assert on time (the machines are shared and noisy).
find_package(benchmark REQUIRED)

add_executable(episode_overhead_benchmark episode_overhead_benchmark.cpp)
target_link_libraries(episode_overhead_benchmark PRIVATE ep::host benchmark::benchmark ep_warnings)
target_include_directories(episode_overhead_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(episode_overhead_benchmark PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A short smoke run keeps the benchmark building and running; its figure is printed, not judged.
add_test(NAME benchmark.episode_overhead.smoke
         COMMAND episode_overhead_benchmark --benchmark_min_time=0.05 --repetitions=1)
set_tests_properties(benchmark.episode_overhead.smoke PROPERTIES LABELS benchmark)

add_executable(training_throughput_benchmark training_throughput_benchmark.cpp)
target_link_libraries(training_throughput_benchmark PRIVATE ep::host ep_warnings)
target_include_directories(training_throughput_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(training_throughput_benchmark PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME benchmark.training_throughput.smoke
         COMMAND training_throughput_benchmark --generations=1)
set_tests_properties(benchmark.training_throughput.smoke PROPERTIES LABELS benchmark)

add_executable(render_benchmark render_benchmark.cpp)
target_link_libraries(render_benchmark PRIVATE ep::host benchmark::benchmark ep_warnings)
target_include_directories(render_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_benchmark PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME benchmark.render.smoke COMMAND render_benchmark --benchmark_min_time=0.05)
set_tests_properties(benchmark.render.smoke PROPERTIES LABELS benchmark)

add_executable(fixed_controller_benchmark fixed_controller_benchmark.cpp)
target_link_libraries(fixed_controller_benchmark PRIVATE ep::host benchmark::benchmark ep_warnings)
target_include_directories(fixed_controller_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fixed_controller_benchmark PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME benchmark.fixed_controller.smoke
         COMMAND fixed_controller_benchmark --benchmark_min_time=0.05)
set_tests_properties(benchmark.fixed_controller.smoke PROPERTIES LABELS benchmark)

if(TARGET ep_firmware_linux)
  add_executable(firmware_tick_benchmark firmware_tick_benchmark.cpp)
  target_link_libraries(firmware_tick_benchmark PRIVATE ep::host ep::firmware_core
                        benchmark::benchmark ep_warnings)
  target_include_directories(firmware_tick_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(firmware_tick_benchmark PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME benchmark.firmware_tick.smoke
           COMMAND firmware_tick_benchmark --benchmark_min_time=0.05)
  set_tests_properties(benchmark.firmware_tick.smoke PROPERTIES LABELS benchmark)

  add_executable(firmware_loop_jitter firmware_loop_jitter.cpp)
  target_link_libraries(firmware_loop_jitter PRIVATE ep_firmware_linux ep_warnings)
  target_include_directories(firmware_loop_jitter PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME benchmark.firmware_loop_jitter.smoke COMMAND firmware_loop_jitter 1 200)
  set_tests_properties(benchmark.firmware_loop_jitter.smoke PROPERTIES LABELS benchmark)
endif()
