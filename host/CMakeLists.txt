# host/: trainer, experiments, exporter and the `ep` program. Uses shared/, MuJoCo, Eigen.
ep_find_mujoco()
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
# ep render: a headless OpenGL context through EGL (Mesa's surfaceless platform).
find_package(OpenGL REQUIRED COMPONENTS EGL)
# Signed weights files: Ed25519 from Debian's libsodium-dev (pkg-config only, no CMake package).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

add_library(ep_host STATIC
  common/atomic_file.cpp
  common/file_hash.cpp
  common/json_file.cpp
  common/number_text.cpp
  config/settings.cpp
  config/toml_config.cpp
  control/mlp_controller.cpp
  design/design_file.cpp
  experiment/sweep_plan.cpp
  export/calibration.cpp
  export/controller_quantizer.cpp
  export/design_export.cpp
  export/fixed_point_command.cpp
  export/muscle_spec.cpp
  export/muscle_spec_files.cpp
  export/parity_check.cpp
  export/scaled_design.cpp
  export/signing.cpp
  export/weights_c_header.cpp
  export/weights_file_loading.cpp
  experiment/sweep_results.cpp
  experiment/sweep_runner.cpp
  optimize/cma_es.cpp
  optimize/ipop_cma_es.cpp
  render/episode_video.cpp
  render/headless_gl_context.cpp
  render/scene_renderer.cpp
  render/video_writer.cpp
  report/base64.cpp
  report/body_matrices.cpp
  report/chart_axes.cpp
  report/html_report.cpp
  report/leg_drawing.cpp
  report/markdown_report.cpp
  report/muscle_color.cpp
  report/report_tables.cpp
  report/svg_document.cpp
  report/sweep_figures.cpp
  sim/design_command.cpp
  sim/design_model.cpp
  sim/episode_result_json.cpp
  sim/episode_runner.cpp
  sim/episode_summary.cpp
  sim/leg_geometry.cpp
  sim/mujoco_handles.cpp
  sim/robot_model.cpp
  train/checkpoint_file.cpp
  train/mpi_session.cpp
  train/parameter_layout.cpp
  train/population_evaluator.cpp
  train/process_evaluator.cpp
  train/trainer.cpp
  train/validated_selection.cpp
  train/training_run.cpp
)
add_library(ep::host ALIAS ep_host)

# MPI is optional: with Debian's libopenmpi-dev, `mpirun -n N ep train` spreads each
# generation over N ranks; without it everything else builds and runs the same.
option(EP_WITH_MPI "Build MPI scale-out of training when MPI is found" ON)
if(EP_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  target_sources(ep_host PRIVATE train/mpi_evaluator.cpp)
  target_compile_definitions(ep_host PUBLIC EP_HAVE_MPI)
  target_link_libraries(ep_host PUBLIC MPI::MPI_CXX)
  set_property(GLOBAL PROPERTY EP_HAVE_MPI ON)
  message(STATUS "ep: MPI scale-out enabled (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "ep: MPI not found; building without MPI scale-out")
endif()
target_include_directories(ep_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ep_host PUBLIC ep::shared mujoco::mujoco nlohmann_json::nlohmann_json
                      Eigen3::Eigen tomlplusplus::tomlplusplus OpenGL::EGL
                      PRIVATE PkgConfig::SODIUM ep_warnings)

# The option parser of the ep subcommands; ep-hil (`ep hil`) parses with it too.
add_library(ep_command_line STATIC cli/command_line.cpp)
target_link_libraries(ep_command_line PUBLIC ep::host PRIVATE ep_warnings)

add_executable(ep
  cli/body_command.cpp
  cli/config_options.cpp
  cli/default_model.cpp
  cli/ep_main.cpp
  cli/eval_command.cpp
  cli/export_command.cpp
  cli/hil_command.cpp
  cli/inspect_command.cpp
  cli/keygen_command.cpp
  cli/progress.cpp
  cli/render_command.cpp
  cli/report_command.cpp
  cli/stop_signal.cpp
  cli/sweep_command.cpp
  cli/train_command.cpp
)
# ep telemetry (and the HIL harness's telemetry check) read the firmware's DDS topics.
if(TARGET ep_telemetry_types)
  target_sources(ep_host PRIVATE telemetry/telemetry_subscriber.cpp)
  target_link_libraries(ep_host PUBLIC ep::telemetry_types)
  target_compile_definitions(ep_host PUBLIC EP_HAVE_DDS)
  target_sources(ep PRIVATE cli/telemetry_command.cpp)
endif()
target_compile_definitions(ep PRIVATE EP_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(ep PRIVATE ep::host ep_command_line ep_warnings)
install(TARGETS ep RUNTIME DESTINATION bin COMPONENT host)
install(FILES ${PROJECT_SOURCE_DIR}/models/wheel_leg.xml DESTINATION share/embodied-perceptron/models
        COMPONENT host)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/designs DESTINATION share/embodied-perceptron/models
        COMPONENT host)
