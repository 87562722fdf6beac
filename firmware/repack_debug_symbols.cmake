# Run by cpack after it made the packages (CPACK_POST_BUILD_SCRIPTS): repacks the
# ep-firmware-dbgsym .ddeb that CPack's DEBUGINFO option writes, which lintian refuses as made
# by CMake 3.25 (its md5sums name build-folder paths, and it has no copyright or changelog).
# As Debian's own dbgsym packages do, its documentation folder becomes a link to ep-firmware's,
# which it depends on; the .debug files are data (0644); md5sums is computed again.
find_program(EP_DPKG_DEB dpkg-deb REQUIRED)
foreach(package IN LISTS CPACK_PACKAGE_FILES)
  if(NOT package MATCHES "-dbgsym_.*\\.ddeb$")
    continue()
  endif()
  set(tree "${package}.tree")
  file(REMOVE_RECURSE "${tree}")
  execute_process(COMMAND ${EP_DPKG_DEB} --raw-extract "${package}" "${tree}"
                  COMMAND_ERROR_IS_FATAL ANY)
  file(GLOB_RECURSE debug_files "${tree}/usr/lib/debug/*.debug")
  foreach(debug_file IN LISTS debug_files)
    file(CHMOD "${debug_file}" PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
  endforeach()
  file(MAKE_DIRECTORY "${tree}/usr/share/doc")
  file(CREATE_LINK ep-firmware "${tree}/usr/share/doc/ep-firmware-dbgsym" SYMBOLIC)
  set(md5sums "")
  foreach(debug_file IN LISTS debug_files)
    file(MD5 "${debug_file}" sum)
    file(RELATIVE_PATH relative "${tree}" "${debug_file}")
    string(APPEND md5sums "${sum}  ${relative}\n")
  endforeach()
  file(WRITE "${tree}/DEBIAN/md5sums" "${md5sums}")
  execute_process(COMMAND ${EP_DPKG_DEB} --root-owner-group --build "${tree}" "${package}.partial"
                  OUTPUT_QUIET COMMAND_ERROR_IS_FATAL ANY)
  file(RENAME "${package}.partial" "${package}")
  file(REMOVE_RECURSE "${tree}")
  message(STATUS "ep-firmware: repacked ${package} (md5sums, documentation link)")
endforeach()
