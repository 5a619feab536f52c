# One static library per folder, each with one job; libridges.so (capi/) exports only the C ABI
# of include/ridges/ridges.h, and the `ridges` tool (cli/) sits beside it.
#
#   base      vectors, boxes, rigid motions, run control, errors      (no dependencies)
#   field     B-spline fields and the sources that are fields          (polynomials, grids, .rbs)
#   fit       least-squares B-spline fields from oriented surface samples (meshes)
#   surface   the isosurface: projection, Monge jet
#   extract   the stages: surface cells, seeds, umbilics, tracing, classification
#   readers   data in: the only code with OpenVDB, assimp, teem, nifticlib
#   meshing   the isosurface as a triangle mesh (OpenVDB's volume-to-mesh)
#   plugin    the readers' and meshing's OpenVDB files are not a static library but the
#             objects ridges_vdb_impl, built into the module libridges_vdb.so, which
#             libridges.so and the CLI load on first use (vdb_loader); tests link them directly
#   run       one extraction end to end: settings, placement, probe
#   output    JSON, VTK, OBJ, PLY
function(ridges_library name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC include)
  target_link_libraries(${name} PRIVATE ridges_warnings)
endfunction()

ridges_library(ridges_base src/base/box.cpp src/base/rigid_motion.cpp)
target_link_libraries(ridges_base PUBLIC Threads::Threads)

ridges_library(ridges_field
  src/field/knot_vector.cpp
  src/field/coefficient_source.cpp
  src/field/bspline_field.cpp
  src/field/polynomial.cpp
  src/field/polynomial_field.cpp
  src/field/dense_grid.cpp
  src/field/bspline_model_file.cpp)
target_link_libraries(ridges_field PUBLIC ridges_base)
# Evaluation runs vectorised for AVX2 (RIDGES_CPU_CLONES) but without fused multiply-adds, so a
# field's values and derivatives are the same on every x86 CPU and exact cancellations stay
# exact (the zero gradient at a polynomial's centre).
set_source_files_properties(src/field/bspline_field.cpp src/field/knot_vector.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

ridges_library(ridges_fit src/fit/spline_fit.cpp src/fit/basis_contraction.cpp
  src/fit/surface_samples.cpp
  src/fit/mesh_measures.cpp src/fit/mesh_frame.cpp src/fit/point_samples.cpp
  src/fit/winding_number.cpp)
target_link_libraries(ridges_fit PUBLIC ridges_field TBB::tbb PRIVATE Eigen3::Eigen)

ridges_library(ridges_surface src/surface/monge_jet.cpp src/surface/surface_projection.cpp)
target_link_libraries(ridges_surface PUBLIC ridges_field)

ridges_library(ridges_extract
  src/extract/extraction_result.cpp
  src/extract/input_proximity.cpp
  src/extract/ridge_jet.cpp
  src/extract/segment_index.cpp
  src/extract/surface_cells.cpp
  src/extract/surface_extent.cpp
  src/extract/surface_loops.cpp
  src/extract/seed_refinement.cpp
  src/extract/seeds.cpp
  src/extract/non_generic.cpp
  src/extract/umbilic_geometry.cpp
  src/extract/umbilics.cpp
  src/extract/ridge_tracer.cpp
  src/extract/tracing.cpp
  src/extract/classification.cpp
  src/extract/confidence.cpp
  src/extract/extract_ridges.cpp)
target_link_libraries(ridges_extract PUBLIC ridges_surface TBB::tbb)

foreach(lib ridges_base ridges_field ridges_fit ridges_surface ridges_extract)
  set_target_properties(${lib} PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endforeach()

ridges_library(ridges_readers
  src/readers/file_type.cpp
  src/readers/load_source.cpp
  src/readers/memory_guard.cpp
  src/readers/mesh_files.cpp
  src/readers/volume_files.cpp
  src/readers/volume_noise.cpp)
target_include_directories(ridges_readers SYSTEM PRIVATE ${TEEM_INCLUDE_DIR} ${NIFTI_INCLUDE_DIR}
  ${NIFTI_INCLUDE_DIR}/nifti)
target_link_libraries(ridges_readers PUBLIC ridges_field ridges_fit
  PRIVATE assimp::assimp ${NIFTI_IO_LIBRARY} ${NIFTI_ZNZ_LIBRARY} ${TEEM_LIBRARY})

# The build's fingerprint (cmake/build_id.cmake): a hash of every source here, so that the
# loader accepts only the module built from the same code.
file(GLOB_RECURSE ridges_native_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(SORT ridges_native_sources)
string(REPLACE ";" "\n" ridges_native_list "${ridges_native_sources}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/native_sources.txt "${ridges_native_list}\n")
set(ridges_build_id ${CMAKE_CURRENT_BINARY_DIR}/generated/ridges_build_id.hpp)
add_custom_command(OUTPUT ${ridges_build_id}
  COMMAND ${CMAKE_COMMAND} -DLIST=${CMAKE_CURRENT_BINARY_DIR}/native_sources.txt
    -DOUT=${ridges_build_id} -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  DEPENDS ${ridges_native_sources} ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  COMMENT "Hashing the sources for the OpenVDB module's build check")
add_custom_target(ridges_build_id DEPENDS ${ridges_build_id})

# Everything that needs OpenVDB (src/plugin/vdb_plugin.hpp says why it is apart): object files
# that libridges_vdb.so is made of, and that tests and benchmarks link directly. No hidden
# visibility for them: OpenVDB registers grid types through inline templates whose statics must
# be shared with libopenvdb (the module still exports only its table).
add_library(ridges_vdb_impl OBJECT
  src/readers/distance_smoothing.cpp
  src/readers/fitted_field.cpp
  src/readers/mesh_field.cpp
  src/readers/points_field.cpp
  src/readers/vdb_field.cpp
  src/readers/vdb_source.cpp
  src/readers/vdb_files.cpp
  src/readers/volume_vdb.cpp
  src/readers/convert.cpp
  src/meshing/isosurface_mesh.cpp
  src/plugin/vdb_linked.cpp)
target_include_directories(ridges_vdb_impl PUBLIC include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(ridges_vdb_impl ridges_build_id)
target_link_libraries(ridges_vdb_impl PUBLIC ridges_readers ridges_extract OpenVDB::openvdb
  PRIVATE ridges_warnings)

# The same entry points for libridges.so and the CLI, loading libridges_vdb.so on first use.
add_library(ridges_vdb_loader OBJECT src/plugin/vdb_loader.cpp)
target_include_directories(ridges_vdb_loader PUBLIC include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(ridges_vdb_loader ridges_build_id)
target_link_libraries(ridges_vdb_loader PUBLIC ridges_readers ridges_extract ${CMAKE_DL_LIBS}
  PRIVATE ridges_warnings)
set_target_properties(ridges_vdb_loader PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

add_library(ridges_vdb MODULE src/plugin/vdb_plugin.cpp)
target_include_directories(ridges_vdb PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(ridges_vdb ridges_build_id)
target_link_libraries(ridges_vdb PRIVATE ridges_vdb_impl ridges_warnings)
set_target_properties(ridges_vdb PROPERTIES
  LINK_OPTIONS "-Wl,--exclude-libs,ALL;-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/plugin/exports.map"
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin/exports.map)

ridges_library(ridges_run src/run/settings.cpp src/run/placement.cpp src/run/probe.cpp
  src/run/extraction_run.cpp)
target_link_libraries(ridges_run PUBLIC ridges_readers ridges_extract)

ridges_library(ridges_output src/output/result_json.cpp src/output/result_files.cpp)
target_link_libraries(ridges_output PUBLIC ridges_run nlohmann_json::nlohmann_json)

add_library(ridges SHARED capi/ridges_c.cpp capi/job.cpp)
target_link_libraries(ridges PRIVATE ridges_output ridges_run ridges_vdb_loader ridges_warnings)
add_dependencies(ridges ridges_vdb)  # loaded at run time from beside it
target_compile_definitions(ridges PRIVATE RIDGES_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(ridges PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LINK_OPTIONS "-Wl,--exclude-libs,ALL;-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map"
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map)

add_executable(ridges_cli cli/main.cpp cli/source_options.cpp cli/probe_command.cpp
  cli/extract_command.cpp cli/convert_command.cpp)
target_link_libraries(ridges_cli PRIVATE ridges_output ridges_run ridges_vdb_loader ridges CLI11::CLI11
  ridges_warnings)
set_target_properties(ridges_cli PROPERTIES OUTPUT_NAME ridges
  BUILD_RPATH "$<TARGET_FILE_DIR:ridges>")
