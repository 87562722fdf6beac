# host/: trainer, experiments, exporter and the `ep` program. Uses shared/, MuJoCo, Eigen.
ep_find_mujoco()
find_package(nlohmann_json 3 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(ep_host STATIC
  common/atomic_file.cpp
  config/settings.cpp
  control/mlp_controller.cpp
  design/design_file.cpp
  optimize/cma_es.cpp
  optimize/ipop_cma_es.cpp
  sim/episode_runner.cpp
  sim/mujoco_handles.cpp
  sim/robot_model.cpp
)
add_library(ep::host ALIAS ep_host)
target_include_directories(ep_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ep_host PUBLIC ep::shared mujoco::mujoco nlohmann_json::nlohmann_json
                      Eigen3::Eigen
                      PRIVATE ep_warnings)

add_executable(ep
  cli/command_line.cpp
  cli/ep_main.cpp
  cli/eval_command.cpp
)
target_link_libraries(ep PRIVATE ep::host ep_warnings)
install(TARGETS ep RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/models/wheel_leg.xml DESTINATION share/embodied-perceptron/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/designs DESTINATION share/embodied-perceptron/models)
