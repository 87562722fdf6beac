# host/: trainer, experiments, exporter and the `ep` program. Uses shared/, MuJoCo, Eigen.
ep_find_mujoco()
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(tinyxml2 REQUIRED)
# ep render: a headless OpenGL context through EGL (Mesa's surfaceless platform).
find_package(OpenGL REQUIRED COMPONENTS EGL)
# Signed weights files: Ed25519 from Debian's libsodium-dev (pkg-config only, no CMake package).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)

# One library per folder, each linking what it uses, so that the build enforces the layering
# (tests/architecture/check_dependency_rule.sh checks the same on the #include lines):
#   common <- config <- control <- design <- sim <- train <- experiment <- report
#   common <- optimize <- train;  sim, weights <- export (the exporter);  sim, report <- render
#   report, export <- export_checks (an export's judging);  train, export <- retune
#   sim <- identify
#   common <- telemetry (with Fast DDS);  everything <- cli (the ep program)
# ep_host_add(NAME <folder> SOURCES <files...> PUBLIC <targets...> PRIVATE <targets...>)
function(ep_host_add)
  cmake_parse_arguments(LIBRARY "" "NAME" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(ep_host_${LIBRARY_NAME} STATIC ${LIBRARY_SOURCES})
  add_library(ep::host_${LIBRARY_NAME} ALIAS ep_host_${LIBRARY_NAME})
  target_include_directories(ep_host_${LIBRARY_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(ep_host_${LIBRARY_NAME} PUBLIC ep::shared ${LIBRARY_PUBLIC}
                        PRIVATE ${LIBRARY_PRIVATE} ep_warnings)
endfunction()

ep_host_add(NAME common
  SOURCES common/atomic_file.cpp common/candump_file.cpp common/candump_log.cpp
          common/file_hash.cpp common/file_paths.cpp common/json_file.cpp common/number_text.cpp
  PUBLIC nlohmann_json::nlohmann_json)
ep_host_add(NAME config
  SOURCES config/command_line.cpp config/settings.cpp config/toml_config.cpp
          config/variations_file.cpp
  PUBLIC ep::host_common tomlplusplus::tomlplusplus)
ep_host_add(NAME control SOURCES control/mlp_controller.cpp PUBLIC ep::host_config)
ep_host_add(NAME design SOURCES design/design_file.cpp design/pulley_scale.cpp
            PUBLIC ep::host_control)
ep_host_add(NAME sim
  SOURCES sim/design_command_source.cpp sim/design_model.cpp sim/episode_result_json.cpp
          sim/episode_runner.cpp sim/episode_summary.cpp sim/leg_geometry.cpp
          sim/mujoco_handles.cpp sim/muscle_tolerance.cpp sim/robot_model.cpp sim/built_robot.cpp
  PUBLIC ep::host_design mujoco::mujoco
  PRIVATE tinyxml2::tinyxml2)
ep_host_add(NAME optimize SOURCES optimize/cma_es.cpp optimize/ipop_cma_es.cpp
  PUBLIC ep::host_common Eigen3::Eigen)
ep_host_add(NAME train
  SOURCES train/checkpoint_file.cpp train/mpi_session.cpp train/parameter_layout.cpp
          train/population_evaluator.cpp train/process_evaluator.cpp train/trainer.cpp
          train/validated_selection.cpp train/training_run.cpp
          train/candidate_fitness.cpp
  PUBLIC ep::host_sim ep::host_optimize)
ep_host_add(NAME experiment
  SOURCES experiment/muscle_tolerances.cpp experiment/robustness.cpp experiment/sweep_plan.cpp
          experiment/sweep_results.cpp
          experiment/sweep_runner.cpp
  PUBLIC ep::host_train)
# The robot on its calibration stand: the plan's design and checks, and the identification of a
# built robot from a stand recording.
ep_host_add(NAME identify
  SOURCES identify/plan_command_source.cpp identify/plan_design.cpp identify/plan_file.cpp
          identify/identification.cpp identify/stand_log.cpp identify/stand_simulator.cpp
  PUBLIC ep::host_sim ep::host_weights Eigen3::Eigen)
ep_host_add(NAME report
  SOURCES report/base64.cpp report/body_matrices.cpp report/chart_axes.cpp
          report/html_report.cpp report/identification_figures.cpp report/leg_drawing.cpp report/markdown_report.cpp
          report/muscle_color.cpp report/report_folder.cpp report/report_tables.cpp
          report/robustness_figures.cpp
          report/svg_document.cpp
          report/sweep_figures.cpp
  PUBLIC ep::host_experiment ep::host_identify)
ep_host_add(NAME weights SOURCES weights/actuators_file_io.cpp weights/signing.cpp
          weights/weights_file_reader.cpp
  PUBLIC ep::host_common PRIVATE PkgConfig::SODIUM)
ep_host_add(NAME export
  SOURCES export/calibration.cpp export/controller_quantizer.cpp export/linear_spring_fit.cpp
          export/measured_muscles.cpp export/muscle_spec.cpp export/muscle_spec_files.cpp
          export/scaled_design.cpp export/weights_c_header.cpp
  PUBLIC ep::host_sim ep::host_weights)
ep_host_add(NAME export_checks
  SOURCES export_checks/built_muscle_checks.cpp export_checks/design_export.cpp
          export_checks/fixed_point_command_source.cpp export_checks/parity_check.cpp
  PUBLIC ep::host_export ep::host_experiment PRIVATE ep::host_report)
ep_host_add(NAME retune
  SOURCES retune/controller_retune.cpp retune/robot_as_built.cpp
  PUBLIC ep::host_train ep::host_export)
ep_host_add(NAME render
  SOURCES render/episode_video.cpp render/headless_gl_context.cpp render/scene_renderer.cpp
          render/video_writer.cpp
  PUBLIC ep::host_sim PRIVATE ep::host_report OpenGL::EGL)

# MPI is optional: with Debian's libopenmpi-dev, `mpirun -n N ep train` spreads each
# generation over N ranks; without it everything else builds and runs the same.
option(EP_WITH_MPI "Build MPI scale-out of training when MPI is found" ON)
if(EP_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  target_sources(ep_host_train PRIVATE train/mpi_evaluator.cpp)
  target_compile_definitions(ep_host_train PUBLIC EP_HAVE_MPI)
  target_link_libraries(ep_host_train PUBLIC MPI::MPI_CXX)
  set_property(GLOBAL PROPERTY EP_HAVE_MPI ON)
  message(STATUS "ep: MPI scale-out enabled (${MPI_CXX_LIBRARIES})")
else()
  message(STATUS "ep: MPI not found; building without MPI scale-out")
endif()

# ep telemetry (and the HIL harness's telemetry check) read the firmware's DDS topics.
if(TARGET ep_telemetry_types)
  ep_host_add(NAME telemetry SOURCES telemetry/telemetry_subscriber.cpp
    PUBLIC ep::host_common PRIVATE ep::telemetry_types)
  target_compile_definitions(ep_host_telemetry PUBLIC EP_HAVE_DDS)
endif()

add_executable(ep
  cli/body_command.cpp
  cli/calibration_plan_command.cpp
  cli/config_options.cpp
  cli/default_model.cpp
  cli/ep_main.cpp
  cli/eval_command.cpp
  cli/export_command.cpp
  cli/hil_command.cpp
  cli/identify_command.cpp
  cli/inspect_command.cpp
  cli/keygen_command.cpp
  cli/progress.cpp
  cli/render_command.cpp
  cli/report_command.cpp
  cli/retune_command.cpp
  cli/robustness_command.cpp
  cli/stop_signal.cpp
  cli/sweep_command.cpp
  cli/train_command.cpp
  cli/training_progress.cpp
)
if(TARGET ep_host_telemetry)
  target_sources(ep PRIVATE cli/telemetry_command.cpp)
  target_link_libraries(ep PRIVATE ep::host_telemetry)
endif()
target_compile_definitions(ep PRIVATE EP_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(ep PRIVATE ep::host_export_checks ep::host_retune ep::host_render ep::host_report ep::host_identify
                      ep_warnings)
install(TARGETS ep RUNTIME DESTINATION bin COMPONENT host)
install(FILES ${PROJECT_SOURCE_DIR}/models/wheel_leg.xml DESTINATION share/embodied-perceptron/models
        COMPONENT host)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/designs DESTINATION share/embodied-perceptron/models
        COMPONENT host)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/variations
        DESTINATION share/embodied-perceptron/models COMPONENT host)
