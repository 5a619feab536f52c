# Writes the add-on zip: one folder `ridges/` with the add-on's Python files, the extension
# manifest and libridges.so. Blender 3.4 installs it as the legacy add-on `ridges`; Blender 4.2+
# as an extension (a manifest in a single top folder is accepted).
# Run with -DADDON_DIR= -DMANIFEST= -DLIBRARY= -DSTAGE= -DZIP=
file(REMOVE_RECURSE "${STAGE}")
file(MAKE_DIRECTORY "${STAGE}/ridges")
file(GLOB addon_files "${ADDON_DIR}/*.py")
file(COPY ${addon_files} "${MANIFEST}" DESTINATION "${STAGE}/ridges")
file(COPY "${LIBRARY}" DESTINATION "${STAGE}/ridges")
file(REMOVE "${ZIP}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${ZIP}" --format=zip ridges
  WORKING_DIRECTORY "${STAGE}" RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "could not write ${ZIP}")
endif()
