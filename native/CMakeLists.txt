# ridges_core: the C++ API (static, position independent), used by the CLI, the tests and the
# shared library. libridges.so exports only the C ABI of include/ridges/ridges.h.
add_library(ridges_core STATIC
  src/box.cpp
  src/similarity.cpp
  src/knot_vector.cpp
  src/coefficient_source.cpp
  src/bspline_field.cpp
  src/polynomial.cpp
  src/monge_jet.cpp
  src/surface_projection.cpp
  src/sources/polynomial_field.cpp
  src/sources/dense_grid.cpp
  src/sources/bspline_model_file.cpp
  src/extract/ridge_types.cpp
  src/extract/ridge_jet.cpp
  src/extract/umbilics.cpp
  src/extract/segment_index.cpp
  src/extract/surface_cells.cpp
  src/extract/seeds.cpp
  src/extract/ridge_tracer.cpp
  src/extract/extract_ridges.cpp
  src/extract/world_transform.cpp
  src/io/result_files.cpp)
target_include_directories(ridges_core PUBLIC include)
target_link_libraries(ridges_core PUBLIC Threads::Threads TBB::tbb nlohmann_json::nlohmann_json PRIVATE ridges_warnings)
set_target_properties(ridges_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# ridges_io: data coming in (OpenVDB, assimp, teem, nifticlib). Heavy headers stay here.
add_library(ridges_io STATIC
  src/sources/io/load_source.cpp
  src/sources/io/vdb_field.cpp
  src/sources/io/vdb_source.cpp
  src/sources/io/mesh_source.cpp
  src/sources/io/volume_files.cpp
  src/sources/io/convert.cpp
  src/sources/io/vdb_files.cpp
  src/sources/io/surface_mesh.cpp
  src/run/extraction_run.cpp)
target_include_directories(ridges_io PUBLIC include)
target_include_directories(ridges_io SYSTEM PRIVATE ${TEEM_INCLUDE_DIR} ${NIFTI_INCLUDE_DIR}
  ${NIFTI_INCLUDE_DIR}/nifti)
target_link_libraries(ridges_io PUBLIC ridges_core
  PRIVATE OpenVDB::openvdb assimp::assimp ${NIFTI_IO_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ${TEEM_LIBRARY}
  ridges_warnings)
# No hidden visibility here: OpenVDB registers grid types through inline templates whose
# statics must be shared with libopenvdb. The shared library still exports only the C ABI.


add_library(ridges SHARED capi/ridges_c.cpp capi/job.cpp)
target_link_libraries(ridges PRIVATE ridges_io ridges_core ridges_warnings)
target_compile_definitions(ridges PRIVATE RIDGES_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(ridges PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LINK_OPTIONS "-Wl,--exclude-libs,ALL;-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map"
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map)

add_executable(ridges_cli cli/main.cpp cli/source_options.cpp cli/probe_command.cpp
  cli/extract_command.cpp cli/convert_command.cpp)
target_link_libraries(ridges_cli PRIVATE ridges_io ridges_core ridges CLI11::CLI11 nlohmann_json::nlohmann_json ridges_warnings)
set_target_properties(ridges_cli PROPERTIES OUTPUT_NAME ridges
  BUILD_RPATH "$<TARGET_FILE_DIR:ridges>")
