cmake_minimum_required(VERSION 3.22)
project(ridges VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RIDGES_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RIDGES_BUILD_TESTS "Build the tests" ON)
option(RIDGES_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets of the readers (clang only; scripts/fuzz.sh): nothing else is built.
option(RIDGES_FUZZ "Build the readers' libFuzzer targets (clang) instead of the tests" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_library(ridges_warnings INTERFACE)
target_compile_options(ridges_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast>
  $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wpedantic>)

if(RIDGES_FUZZ)
  set(RIDGES_BUILD_TESTS OFF)
  set(RIDGES_BUILD_BENCH OFF)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RIDGES_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Data readers (Debian: libopenvdb-dev, libassimp-dev, libnifti2-dev, libteem-dev).
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(assimp REQUIRED)
# Debian's NIFTIConfig.cmake points at files that are not installed: find the library directly.
find_path(NIFTI_INCLUDE_DIR nifti/nifti1_io.h REQUIRED)
find_library(NIFTI_IO_LIBRARY niftiio REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY teem REQUIRED)

add_subdirectory(native)

# The add-on zip, build/ridges-VERSION.zip (built with everything else), with the libraries
# libridges.so needs; patchelf (Debian: patchelf) points their RUNPATH at the add-on's folder.
# The bundling is written for Linux (ELF) only: elsewhere the zip is not built by default.
set(addon_zip_all ALL)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  find_program(PATCHELF_EXECUTABLE patchelf REQUIRED)
else()
  set(addon_zip_all "")
  message(WARNING "addon_zip bundles libraries on Linux only (README, Blender add-on)")
endif()
file(READ ${PROJECT_SOURCE_DIR}/blender_manifest.toml manifest_text)
string(REGEX MATCH "\nversion = \"([^\"]+)\"" _ "${manifest_text}")
if(NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "blender_manifest.toml version ${CMAKE_MATCH_1} != project ${PROJECT_VERSION}")
endif()
set(RIDGES_ADDON_ZIP ${CMAKE_BINARY_DIR}/ridges-${PROJECT_VERSION}.zip)
file(GLOB addon_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/addon/*.py)
add_custom_command(OUTPUT ${RIDGES_ADDON_ZIP}
  COMMAND ${CMAKE_COMMAND} -DADDON_DIR=${PROJECT_SOURCE_DIR}/addon
    -DMANIFEST=${PROJECT_SOURCE_DIR}/blender_manifest.toml -DLIBRARY=$<TARGET_FILE:ridges>
    -DPLUGIN=$<TARGET_FILE:ridges_vdb>
    -DSTAGE=${CMAKE_BINARY_DIR}/addon-stage -DZIP=${RIDGES_ADDON_ZIP}
    -DPATCHELF=${PATCHELF_EXECUTABLE} -DSTRIP=${CMAKE_STRIP}
    -P ${PROJECT_SOURCE_DIR}/cmake/package_addon.cmake
  DEPENDS ridges ridges_vdb ${addon_sources} ${PROJECT_SOURCE_DIR}/blender_manifest.toml
    ${PROJECT_SOURCE_DIR}/cmake/package_addon.cmake
  COMMENT "Packaging the Blender add-on ${RIDGES_ADDON_ZIP}")
add_custom_target(addon_zip ${addon_zip_all} DEPENDS ${RIDGES_ADDON_ZIP})

if(RIDGES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RIDGES_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(RIDGES_BUILD_BENCH)
  add_subdirectory(bench)
endif()
