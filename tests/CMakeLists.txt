# Test suite: GoogleTest binaries registered with ctest, one ctest entry per test case, each
# labelled: unit, integration, hil, slow, fuzz, deploy. Sources mirror the tree they test.
find_package(GTest REQUIRED)
include(GoogleTest)

# ep_add_test(NAME <target> SOURCES <files...> LABELS <labels...> [LIBRARIES <targets...>])
function(ep_add_test)
  cmake_parse_arguments(TEST "" "NAME" "SOURCES;LABELS;LIBRARIES" ${ARGN})
  add_executable(${TEST_NAME} ${TEST_SOURCES})
  target_link_libraries(${TEST_NAME} PRIVATE ${TEST_LIBRARIES} GTest::gtest_main ep_warnings)
  target_include_directories(${TEST_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${TEST_NAME} PRIVATE EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${TEST_NAME}
                       WORKING_DIRECTORY ${PROJECT_BINARY_DIR}
                       PROPERTIES LABELS "${TEST_LABELS}"
                       DISCOVERY_TIMEOUT 60)
endfunction()

ep_add_test(NAME shared_test
            SOURCES shared/body/body_network_test.cpp shared/body/equivalence_transform_test.cpp
                    shared/body/two_legs_test.cpp shared/util/sha256_test.cpp
                    shared/util/crc32_test.cpp shared/fixed/fixed_point_test.cpp
                    shared/fixed/tanh_table_test.cpp shared/fixed/fixed_controller_test.cpp
                    shared/weights/weights_file_test.cpp shared/weights/key_file_test.cpp
                    shared/motor/torque_speed_envelope_test.cpp
                    shared/motor/mit_protocol_test.cpp shared/motor/actuators_file_test.cpp
                    shared/fixed/actuators_fit_test.cpp shared/util/json_reader_test.cpp
                    shared/calibration/calibration_plan_test.cpp
                    shared/calibration/calibration_plan_file_test.cpp
                    shared/util/option_spec_test.cpp
            LABELS unit
            LIBRARIES ep::shared)

ep_add_test(NAME firmware_core_test
            SOURCES firmware/core/firmware_core_test.cpp
            LABELS unit
            LIBRARIES ep::firmware_core)
if(TARGET ep_firmware_linux)
  ep_add_test(NAME firmware_linux_test
              SOURCES firmware/linux/control_loop_test.cpp firmware/linux/firmware_options_test.cpp
              LABELS unit
              LIBRARIES ep_firmware_linux)
  # The built ep-firmware program's refusals (no CAN needed: they come before the bus). Not in
  # a cross build: there the tests run under an emulator, and the program they would start
  # cannot run on the build machine.
  if(NOT CMAKE_CROSSCOMPILING)
    ep_add_test(NAME ep_firmware_cli_test
                SOURCES firmware/linux/ep_firmware_cli_test.cpp
                LABELS integration
                LIBRARIES ep::shared)
    target_compile_definitions(ep_firmware_cli_test PRIVATE
                               EP_FIRMWARE_PROGRAM="$<TARGET_FILE:ep-firmware>"
                               EP_PROJECT_VERSION="${PROJECT_VERSION}")
    add_dependencies(ep_firmware_cli_test ep-firmware)
  endif()
  if(TARGET ep_telemetry_types AND EP_BUILD_HOST)
    # The firmware's DDS publisher against the host's subscriber, plain and with DDS Security.
    ep_add_test(NAME dds_telemetry_test
                SOURCES firmware/linux/dds_telemetry_test.cpp
                LABELS integration
                LIBRARIES ep_firmware_linux ep::host_telemetry)
  endif()
  if(NOT CMAKE_CROSSCOMPILING)
    # The Debian package of ep-firmware: program, systemd unit, conffiles (it runs the program).
    add_test(NAME firmware.debian_package
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_debian_package.sh
                     ${PROJECT_BINARY_DIR})
    set_tests_properties(firmware.debian_package PROPERTIES LABELS integration)
  endif()
endif()
# firmware/core references no allocator, exception runtime, RTTI or OS function.
add_test(NAME firmware.core_symbols
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_core_symbols.sh
                 $<TARGET_FILE:ep_firmware_core> ${CMAKE_NM})
set_tests_properties(firmware.core_symbols PROPERTIES LABELS unit)
if(NOT CMAKE_CROSSCOMPILING)
  # firmware/core cross-built for a Cortex-M4F: no heap, no exception tables in the image.
  add_test(NAME firmware.cortex_m_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/cortex_m_build.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cortex-m)
  set_tests_properties(firmware.cortex_m_build PROPERTIES LABELS integration TIMEOUT 300)
  # The firmware cross-built for aarch64 against the target's sysroot (with Fast DDS), its
  # tests run under qemu-aarch64-static, its Debian package built and checked.
  add_test(NAME firmware.aarch64_cross_build
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/cross_build.sh ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/aarch64 aarch64-linux-gnu --sysroot)
  set_tests_properties(firmware.aarch64_cross_build PROPERTIES
                       LABELS integration TIMEOUT 1200 FIXTURES_SETUP arm64_build)
endif()

if(EP_BUILD_HOST)
  # The HIL harness's parts that need no CAN bus: drivers, scenarios, recordings, checks.
  ep_add_test(NAME hil_unit_test
              SOURCES hil/plant/emulated_motor_test.cpp hil/plant/bus_plant_test.cpp
                      hil/scenario/scenario_test.cpp
                      hil/check/bit_exact_check_test.cpp
                      hil/check/release_check_test.cpp hil/dbc/dbc_file_test.cpp
                      hil/harness/hil_judgement_test.cpp hil/harness/bench_drivers_test.cpp
                      hil/tunnel/tunnel_test.cpp
              LABELS unit
              LIBRARIES ep_hil)
endif()

# HIL (docs/design.md section 9): the unmodified firmware program against the simulated robot on
# real SocketCAN: natively where vcan exists, otherwise inside the VM of hil/vm/run (this project's
# CI machines); hil/can_environment.sh decides, and under CI=true never skips. Each test has
# its own vcan interface and DDS domain so that native runs in parallel do not hear each other.
if(EP_BUILD_HOST AND TARGET ep-firmware AND NOT CMAKE_CROSSCOMPILING)
  set(_ep_can_environment ${PROJECT_SOURCE_DIR}/hil/can_environment.sh
      --share ${PROJECT_SOURCE_DIR} --share ${PROJECT_BINARY_DIR} --vcan 20)
  # The runs' folder: every --out below is one folder inside it (a command creates only the last
  # folder of its --out path).
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/hil-runs)
  set(_ep_hil_weights ${PROJECT_BINARY_DIR}/hil-runs/weights/controller.epw)
  add_test(NAME hil.export_weights
           COMMAND $<TARGET_FILE:ep> export
                   ${PROJECT_SOURCE_DIR}/models/designs/trained_single_neuron.json
                   --tolerance-robots 0 --linear-fit-postures 1
                   --out ${PROJECT_BINARY_DIR}/hil-runs/weights)
  set_tests_properties(hil.export_weights PROPERTIES LABELS hil FIXTURES_SETUP hil_weights)
  add_test(NAME hil.vcan_smoke
           COMMAND ${_ep_can_environment} -- ${CMAKE_CURRENT_SOURCE_DIR}/hil/vcan_smoke.sh)
  set_tests_properties(hil.vcan_smoke PROPERTIES LABELS hil SKIP_RETURN_CODE 77 TIMEOUT 600)
  set(_ep_interface 2)
  # The scenarios run whole in a one-CPU VM where the kernel has no vcan, not through the tunnel:
  # two at a time on two cores, a lockstep that hands each tick between the plant here and two
  # guest CPUs waits for the scheduler (ctest -j2 -L hil: 419 s that way, 296 s this way;
  # docs/benchmarks.md, "HIL through the tunnel").
  # vcan9 and DDS domain 49 are firmware.on_vcan's.
  set(_ep_hil_scenarios nominal frame_loss delay silent_motor motor_error stuck_encoder bus_silence
                         bad_sync second_sync spoofed_feedback duplicate_feedback foreign_master
                         flood bus_noise built_robot stand stand_loaded)
  foreach(_ep_scenario ${_ep_hil_scenarios})
    if(_ep_interface EQUAL 9)
      set(_ep_interface 10)
    endif()
    math(EXPR _ep_domain "40 + ${_ep_interface}")
    add_test(NAME hil.scenario.${_ep_scenario}
             COMMAND ${_ep_can_environment} --cpus 1 -- $<TARGET_FILE:ep-hil>
                     --design ${PROJECT_SOURCE_DIR}/models/designs/trained_single_neuron.json
                     --weights ${_ep_hil_weights} --can vcan${_ep_interface}
                     --scenario ${PROJECT_SOURCE_DIR}/hil/scenarios/${_ep_scenario}.json
                     --firmware $<TARGET_FILE:ep-firmware> --dds-domain ${_ep_domain}
                     --out ${PROJECT_BINARY_DIR}/hil-runs/${_ep_scenario})
    set_tests_properties(hil.scenario.${_ep_scenario} PROPERTIES
                         LABELS hil FIXTURES_REQUIRED hil_weights SKIP_RETURN_CODE 77
                         TIMEOUT 1500 FIXTURES_SETUP hil_reports)
    if(_ep_scenario MATCHES "^stand")
      # The stand's recordings are what hil.stand_identification identifies.
      set_tests_properties(hil.scenario.${_ep_scenario} PROPERTIES
                           FIXTURES_SETUP "hil_reports;hil_stand")
    endif()
    math(EXPR _ep_interface "${_ep_interface} + 1")
  endforeach()
  # ep identify on the firmware's stand recordings: the plant's robot within the targets. One
  # ctest entry (not discovered case by case) so that it can wait for the stand's recordings.
  add_executable(hil_stand_identification_test hil/stand_identification_test.cpp)
  target_link_libraries(hil_stand_identification_test PRIVATE ep::host_common GTest::gtest_main
                        ep_warnings)
  target_include_directories(hil_stand_identification_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(hil_stand_identification_test PRIVATE
                             EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EP_PROGRAM="$<TARGET_FILE:ep>"
                             EP_HIL_RUNS_DIR="${PROJECT_BINARY_DIR}/hil-runs")
  add_dependencies(hil_stand_identification_test ep)
  add_test(NAME hil.stand_identification COMMAND hil_stand_identification_test)
  set_tests_properties(hil.stand_identification PROPERTIES
                       LABELS hil FIXTURES_REQUIRED "hil_stand;hil_weights" TIMEOUT 600)
  # The tunnel's runs against the runs of before (a native vcan, else all in the VM): the same
  # recordings byte for byte, the same ticks, frames and distances.
  add_test(NAME hil.tunnel_matches_vm
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil/tunnel_matches_vm.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(hil.tunnel_matches_vm PROPERTIES
                       LABELS hil FIXTURES_REQUIRED hil_weights TIMEOUT 900)
  # The scenarios' report.json and actuators.json against docs/output-keys.md.
  add_executable(hil_report_keys_test hil/report_keys_test.cpp support/output_keys.cpp)
  target_link_libraries(hil_report_keys_test PRIVATE ep::host_common GTest::gtest_main ep_warnings)
  target_include_directories(hil_report_keys_test PRIVATE ${PROJECT_SOURCE_DIR})
  string(JOIN "," _ep_hil_scenario_list ${_ep_hil_scenarios})
  target_compile_definitions(hil_report_keys_test PRIVATE
                             EP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EP_HIL_RUNS_DIR="${PROJECT_BINARY_DIR}/hil-runs"
                             EP_HIL_SCENARIOS="${_ep_hil_scenario_list}")
  add_test(NAME hil.report_keys COMMAND hil_report_keys_test)
  set_tests_properties(hil.report_keys PROPERTIES
                       LABELS hil FIXTURES_REQUIRED hil_reports
                       SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  # The board's workflow on fresh Debian 12 trees: the amd64 and arm64 packages installed with
  # apt, the installed program run; on amd64 the unit verified, conffiles kept on upgrade, and
  # the installed program started as the unit against the HIL plant. Its VM has two CPUs (the
  # plant and the firmware side by side), so ctest runs nothing beside it.
  add_test(NAME firmware.deploy
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/firmware/deploy_test.sh ${PROJECT_SOURCE_DIR}
                   ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/aarch64)
  set_tests_properties(firmware.deploy PROPERTIES
                       LABELS deploy TIMEOUT 1800 FIXTURES_REQUIRED "hil_weights;arm64_build"
                       PROCESSORS 2)
  # The firmware's end-to-end check on CAN: arming, SAFE causes, telemetry, real time. Two VM
  # CPUs: in real time the plant and the firmware must run side by side.
  add_test(NAME firmware.on_vcan
           COMMAND ${_ep_can_environment} --cpus 2 --
                   ${CMAKE_CURRENT_SOURCE_DIR}/firmware/firmware_on_vcan.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} vcan9 49)
  set_tests_properties(firmware.on_vcan PROPERTIES
                       LABELS "hil;integration" FIXTURES_REQUIRED hil_weights
                       SKIP_RETURN_CODE 77 TIMEOUT 1500 PROCESSORS 2)
endif()

# The dependency rule of docs/design.md section 4, checked on the sources' #include lines.
add_test(NAME architecture.dependency_rule
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_dependency_rule.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.dependency_rule PROPERTIES LABELS unit)
# ... and that check on made-up trees: each kind of forbidden include is caught.
add_test(NAME architecture.dependency_rule_catches_violations
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_dependency_rule_test.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.dependency_rule_catches_violations PROPERTIES LABELS unit)
# Every document a tracked file names (a Markdown file, a docs/ path, a Markdown link target) is
# in the repository (docs/design.md section 4.3); skipped (77) outside a git work tree.
add_test(NAME architecture.document_references
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_document_references.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.document_references PROPERTIES LABELS unit
                     SKIP_RETURN_CODE 77)
# ... and that check on a made-up git tree: good references pass, each dangling kind is caught.
add_test(NAME architecture.document_references_catches_dangling
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_document_references_test.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.document_references_catches_dangling PROPERTIES LABELS unit
                     SKIP_RETURN_CODE 77)
# Every shell script passes shellcheck's warnings (skipped, 77, without shellcheck).
add_test(NAME architecture.shell_scripts
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_shell_scripts.sh
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.shell_scripts PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
# The command reference pages hold exactly what ep, ep-firmware and ep-hil print for --help
# (docs/commands/; tests/docs/command_pages.sh write BUILD_DIR SOURCE_DIR rewrites them).
if(TARGET ep AND TARGET ep-firmware AND TARGET ep-hil)
  add_test(NAME docs.command_pages
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/command_pages.sh check ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.command_pages PROPERTIES LABELS integration)
endif()
# ... and that check on a made-up page: drift of each kind is caught, write mends it.
add_test(NAME docs.command_pages_catches_drift
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/command_pages_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.command_pages_catches_drift PROPERTIES LABELS unit)

if(EP_BUILD_HOST)
  ep_add_test(NAME host_unit_test
              SOURCES host/config/settings_test.cpp
                      host/config/command_line_test.cpp
                      host/config/toml_config_test.cpp
                      host/config/variations_file_test.cpp
                      host/control/mlp_controller_test.cpp
                      host/design/design_file_test.cpp
                      host/sim/reward_test.cpp
                      host/common/atomic_file_test.cpp
                      host/common/candump_file_test.cpp
                      host/common/list_text_test.cpp
                      host/report/figures_test.cpp
                      host/report/report_tables_test.cpp
              LABELS unit
              LIBRARIES ep::host_report)
  ep_add_test(NAME host_optimize_test
              SOURCES host/optimize/cma_es_test.cpp
                      host/train/parameter_layout_test.cpp
                      host/train/checkpoint_file_test.cpp
                      host/train/validated_selection_test.cpp
                      host/train/candidate_fitness_test.cpp
              LABELS unit
              LIBRARIES ep::host_train)
  ep_add_test(NAME shipped_designs_test
              SOURCES models/shipped_designs_test.cpp
              LABELS integration
              LIBRARIES ep::host_train)
  ep_add_test(NAME host_train_test
              SOURCES host/train/trainer_test.cpp
                      host/experiment/sweep_test.cpp
                      host/experiment/robustness_test.cpp
                      host/experiment/muscle_tolerances_test.cpp
              LABELS integration
              LIBRARIES ep::host_report)
  ep_add_test(NAME host_export_test
              SOURCES host/export/linear_spring_fit_test.cpp
                      host/export/measured_muscles_test.cpp
                      host/export/muscle_spec_test.cpp
                      host/export_checks/export_parity_test.cpp
              LABELS integration
              LIBRARIES ep::host_export_checks)
  ep_add_test(NAME host_simulation_test
              SOURCES host/sim/robot_model_test.cpp
                      host/sim/model_stability_test.cpp
                      host/sim/episode_runner_test.cpp
                      host/sim/built_robot_test.cpp
                      host/sim/leg_geometry_test.cpp
              LABELS integration
              LIBRARIES ep::host_sim)
  # The stand: plans, recordings of the firmware's core playing them (tests/support/
  # stand_bench.h links the core and the HIL's emulated drivers), identification.
  ep_add_test(NAME host_identify_test
              SOURCES host/identify/stand_test.cpp host/identify/stand_log_test.cpp
                      host/identify/stand_simulator_test.cpp
                      host/identify/identification_test.cpp
              LABELS integration
              LIBRARIES ep::host_identify ep_hil ep::firmware_core)
  # Tests that run the built `ep` program (tests/support/run_ep.h).
  function(ep_add_cli_test name source)
    ep_add_test(NAME ${name} SOURCES ${source} LABELS integration LIBRARIES ep::host_experiment)
    target_compile_definitions(${name} PRIVATE EP_PROGRAM="$<TARGET_FILE:ep>")
    add_dependencies(${name} ep)
  endfunction()
  ep_add_cli_test(ep_cli_test host/cli/ep_cli_test.cpp)
  ep_add_cli_test(ep_train_cli_test host/cli/ep_train_cli_test.cpp)
  ep_add_cli_test(ep_report_cli_test host/cli/ep_report_cli_test.cpp)
  ep_add_cli_test(ep_export_cli_test host/cli/ep_export_cli_test.cpp)
  ep_add_cli_test(ep_retune_cli_test host/cli/ep_retune_cli_test.cpp)
  ep_add_cli_test(ep_identify_cli_test host/cli/ep_identify_cli_test.cpp)
  target_link_libraries(ep_identify_cli_test PRIVATE ep::host_identify ep_hil ep::firmware_core)
  # docs/output-keys.md against every JSON file the commands write (the stand's recordings as
  # the identify CLI test makes them).
  ep_add_cli_test(output_keys_test docs/output_keys_test.cpp)
  target_sources(output_keys_test PRIVATE support/output_keys.cpp)
  target_link_libraries(output_keys_test PRIVATE ep::host_identify ep_hil ep::firmware_core)
  if(TARGET ep_telemetry_types)
    ep_add_cli_test(ep_hil_cli_test hil/ep_hil_cli_test.cpp)
    add_dependencies(ep_hil_cli_test ep-hil)
  endif()
  # The weights-file reader, the firmware core's CAN path and the calibration plan parser under
  # libFuzzer, 30 s each (clang, see the script).
  foreach(_ep_fuzz_target weights_reader firmware_core calibration_plan)
    add_test(NAME fuzz.${_ep_fuzz_target}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${_ep_fuzz_target}
                     ${PROJECT_SOURCE_DIR} $<TARGET_FILE:ep> ${CMAKE_CURRENT_BINARY_DIR}/fuzz 30)
    set_tests_properties(fuzz.${_ep_fuzz_target} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
  # With MPI: a 2-rank run on localhost equals the threaded run.
  find_program(EP_MPIRUN mpirun)
  get_property(ep_have_mpi GLOBAL PROPERTY EP_HAVE_MPI)
  if(ep_have_mpi AND EP_MPIRUN)
    add_test(NAME train.mpi_two_ranks_match_threads
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host/train/mpi_train_test.sh $<TARGET_FILE:ep>)
    set_tests_properties(train.mpi_two_ranks_match_threads PROPERTIES LABELS integration)
    add_test(NAME sweep.mpi_two_ranks_match_threads
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/host/experiment/mpi_sweep_test.sh $<TARGET_FILE:ep>)
    set_tests_properties(sweep.mpi_two_ranks_match_threads PROPERTIES LABELS integration)
  endif()

endif()

if(EP_BUILD_HOST AND EP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
