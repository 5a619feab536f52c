find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(ridges_tests
  test_field_jet.cpp
  test_bspline_field.cpp
  test_polynomial.cpp
  test_sources.cpp
  test_monge_jet.cpp
  test_grid_convergence.cpp
  test_extraction.cpp
  test_ridge_tracer.cpp
  test_stages.cpp
  test_real_data_in.cpp
  test_confidence_model.cpp
  test_fit.cpp
  test_fit_kernel.cpp
  test_fit_halving.cpp
  test_volume_noise.cpp
  test_isosurface_mesh.cpp
  test_open_mesh.cpp
  test_mesh_frame.cpp
  test_rotation_invariance.cpp
  test_input_proximity.cpp
  test_umbilic_isolation.cpp)
# native/src for the private parts tested on their own (test_fit_kernel.cpp, test_fit_halving.cpp).
target_include_directories(ridges_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/native/src)
if(RIDGES_SANITIZE)
  target_compile_definitions(ridges_tests PRIVATE RIDGES_SANITIZED=1)
endif()
target_link_libraries(ridges_tests PRIVATE ridges_output ridges_run ridges_vdb_impl OpenVDB::openvdb GTest::gtest_main ridges_warnings)
gtest_discover_tests(ridges_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

# The fit kernel's test again, on the baseline build of the kernel alone (without the AVX2
# clone that this machine's CPU would pick).
add_executable(ridges_fit_kernel_baseline test_fit_kernel.cpp
  ${PROJECT_SOURCE_DIR}/native/src/fit/basis_contraction.cpp)
target_include_directories(ridges_fit_kernel_baseline PRIVATE ${PROJECT_SOURCE_DIR}/native/include
  ${PROJECT_SOURCE_DIR}/native/src)
target_compile_definitions(ridges_fit_kernel_baseline PRIVATE RIDGES_NO_CPU_CLONES)
target_link_libraries(ridges_fit_kernel_baseline PRIVATE GTest::gtest_main ridges_warnings)
add_test(NAME fit_kernel_baseline COMMAND ridges_fit_kernel_baseline)
set_tests_properties(fit_kernel_baseline PROPERTIES LABELS unit)

add_subdirectory(fuzz)  # the fuzz targets as replay tools of their regression inputs

add_executable(ridges_c_abi_test test_c_abi.c)
target_link_libraries(ridges_c_abi_test PRIVATE ridges m ridges_warnings)
target_include_directories(ridges_c_abi_test PRIVATE ${PROJECT_SOURCE_DIR}/native/include)
add_test(NAME c_abi COMMAND ridges_c_abi_test)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli COMMAND Python3::Interpreter -m unittest -v test_cli test_addon_loader
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set(cli_env "RIDGES_CLI=$<TARGET_FILE:ridges_cli>;RIDGES_LIBRARY=$<TARGET_FILE:ridges>")
if(RIDGES_SANITIZE)
  # An unsanitized Python can only dlopen the sanitized library with the runtimes preloaded;
  # Python's own allocations would then read as leaks, so leak checks are off for this test.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
    OUTPUT_VARIABLE ubsan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  list(APPEND cli_env "LD_PRELOAD=${asan_runtime}:${ubsan_runtime}" "ASAN_OPTIONS=detect_leaks=0")
endif()
set_tests_properties(cli PROPERTIES ENVIRONMENT "${cli_env}")

# The add-on zip is self-contained: each library in it resolves inside the unpacked folder or
# to glibc and the C++ runtime, and libridges.so loads from there. Not in the sanitizer
# configuration: its library needs the ASan runtime preloaded, which the zip does not bundle.
if(NOT RIDGES_SANITIZE AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME addon_package
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.py
      ${RIDGES_ADDON_ZIP})
  set_tests_properties(addon_package PROPERTIES TIMEOUT 120 LABELS package)
endif()

# The add-on in headless Blender (Debian's blender, installed by scripts/setup.sh): the zip is
# installed into a temporary user folder and tested there. Not in the sanitizer configuration:
# Blender would need the sanitizer runtimes preloaded.
if(NOT RIDGES_SANITIZE)
  find_program(BLENDER_EXECUTABLE blender)
  if(BLENDER_EXECUTABLE)
    add_test(NAME blender_addon
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/blender/run_blender_tests.py
        ${BLENDER_EXECUTABLE} ${RIDGES_ADDON_ZIP} $<TARGET_FILE:ridges_cli>)
    add_test(NAME blender_primitives
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_primitives.py
        ${BLENDER_EXECUTABLE} $<TARGET_FILE:ridges_cli>)
    set_tests_properties(blender_primitives PROPERTIES TIMEOUT 600 LABELS blender)
    add_test(NAME blender_batch
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_batch.py
        ${BLENDER_EXECUTABLE} ${RIDGES_ADDON_ZIP})
    add_test(NAME blender_batch_engines
      COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_batch_engines.py
        ${BLENDER_EXECUTABLE})
    set_tests_properties(blender_batch_engines PROPERTIES TIMEOUT 600 LABELS blender)
  else()
    add_test(NAME blender_addon COMMAND ${CMAKE_COMMAND} -E echo
      "blender not found: run scripts/setup.sh (Debian package blender)")
    set_tests_properties(blender_addon PROPERTIES WILL_FAIL ON)
  endif()
  set_tests_properties(blender_addon PROPERTIES TIMEOUT 1200 LABELS blender)
  if(TEST blender_batch)
    set_tests_properties(blender_batch PROPERTIES TIMEOUT 900 LABELS blender)
  endif()
endif()
