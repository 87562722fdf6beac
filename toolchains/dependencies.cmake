# Finds the Debian packages the host side needs (toolchains/install-dependencies.sh installs
# them) and works around the packaging bugs of Debian's MuJoCo 2.2.2 (docs/dependencies.md
# section 1).

# ep_find_mujoco(): defines the imported target mujoco::mujoco, usable with or without the
# packages its config file wrongly drags in.
macro(ep_find_mujoco)
  # Bug 1: mujocoConfig.cmake calls find_dependency(OpenGL) although nothing of MuJoCo's public
  # API needs GL headers for simulation. libgl-dev/libopengl-dev satisfy it; the install script
  # installs them. Fail with the fix spelled out rather than CMake's generic message.
  find_package(OpenGL QUIET)
  if(NOT OpenGL_FOUND)
    message(FATAL_ERROR "MuJoCo's CMake package needs OpenGL development files: "
                        "run toolchains/install-dependencies.sh (libgl-dev libopengl-dev)")
  endif()
  find_package(mujoco 2.2 REQUIRED CONFIG)
  # Bug 2: the exported target lists /usr/include/libqhull_r/ in its include directories, which
  # exists only with libqhull-dev installed; CMake refuses a target naming a missing include
  # directory. Keep only the directories that exist.
  get_target_property(_ep_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_ep_mujoco_existing_includes "")
  foreach(_ep_directory IN LISTS _ep_mujoco_includes)
    if(EXISTS "${_ep_directory}")
      list(APPEND _ep_mujoco_existing_includes "${_ep_directory}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
                        INTERFACE_INCLUDE_DIRECTORIES "${_ep_mujoco_existing_includes}")
endmacro()
