# Writes the add-on zip: one folder `ridges/` with the add-on's Python files, the extension
# manifest, libridges.so, libridges_vdb.so (its OpenVDB readers, loaded when a source needs
# them) and in `ridges/lib/` every shared library the two need beyond the base
# system, so the add-on runs in any Linux Blender, not only on a machine with Debian 12's
# OpenVDB, TBB, assimp, teem and nifti. Blender 3.4 installs it as the legacy add-on `ridges`;
# Blender 4.2+ as an extension (a manifest in a single top folder is accepted).
# Run with -DADDON_DIR= -DMANIFEST= -DLIBRARY= -DPLUGIN= -DSTAGE= -DZIP= -DPATCHELF= -DSTRIP=
if(NOT PATCHELF)
  message(FATAL_ERROR "bundling the add-on's libraries is written for Linux (patchelf) only")
endif()
file(REMOVE_RECURSE "${STAGE}")
file(MAKE_DIRECTORY "${STAGE}/ridges/lib")
file(GLOB addon_files "${ADDON_DIR}/*.py")
file(COPY ${addon_files} "${MANIFEST}" DESTINATION "${STAGE}/ridges")

# Not bundled: glibc and the C++ runtime (every Linux Blender has them, and a second copy of
# either in one process is trouble), and the sanitizer runtimes of a RIDGES_SANITIZE build
# (they must be preloaded before anything else anyway; tests/CMakeLists.txt says more).
string(CONCAT base_system "^(linux-vdso|ld-linux-x86-64|libc|libm|libmvec|libpthread|libdl|librt"
  "|libutil|libresolv|libanl|libstdc\\+\\+|libgcc_s|lib(a|ub|l|t|hwa)san)\\.so")
# The closure from the libraries' dynamic sections (NEEDED, RUNPATH), resolved as the loader
# would on this machine: never a list by hand.
file(GET_RUNTIME_DEPENDENCIES LIBRARIES "${LIBRARY}" "${PLUGIN}"
  RESOLVED_DEPENDENCIES_VAR bundled UNRESOLVED_DEPENDENCIES_VAR missing
  PRE_EXCLUDE_REGEXES "${base_system}")
if(missing)
  message(FATAL_ERROR "libridges.so or libridges_vdb.so needs libraries this machine does not have: ${missing}")
endif()

function(stage_library from to runpath)
  # Copied under the name the loader looks for (a soname symlink is followed, not copied).
  file(COPY_FILE "${from}" "${to}")
  file(CHMOD "${to}" PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
  # strip before patchelf: strip can break a file patchelf has grown.
  execute_process(COMMAND "${STRIP}" --strip-unneeded "${to}" RESULT_VARIABLE failed)
  if(NOT failed)
    # RUNPATH is searched only for an object's own NEEDED: every copy needs its own.
    execute_process(COMMAND "${PATCHELF}" --set-rpath "${runpath}" "${to}" RESULT_VARIABLE failed)
  endif()
  if(failed)
    message(FATAL_ERROR "could not strip and patch ${to}")
  endif()
endfunction()

stage_library("${LIBRARY}" "${STAGE}/ridges/libridges.so" "$ORIGIN/lib")
stage_library("${PLUGIN}" "${STAGE}/ridges/libridges_vdb.so" "$ORIGIN/lib")
foreach(dependency IN LISTS bundled)
  get_filename_component(name "${dependency}" NAME)
  stage_library("${dependency}" "${STAGE}/ridges/lib/${name}" "$ORIGIN")
endforeach()
list(LENGTH bundled count)
message(STATUS "add-on zip: libridges.so, libridges_vdb.so and ${count} libraries in ridges/lib")

file(REMOVE "${ZIP}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${ZIP}" --format=zip ridges
  WORKING_DIRECTORY "${STAGE}" RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "could not write ${ZIP}")
endif()
