# Fuzz targets, one per reader (fuzz_reader.cpp with the reader chosen at compile time).
# With RIDGES_FUZZ (clang, scripts/fuzz.sh) they are libFuzzer binaries; otherwise each is a
# replay tool run by CTest on the saved regression inputs in regressions/<target>/.
# targets.txt: one target a line, "NAME READER EXTENSION" (scripts/fuzz.sh reads it too).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt ridges_fuzz_targets)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt)
foreach(entry ${ridges_fuzz_targets})
  if(entry MATCHES "^#")
    continue()
  endif()
  string(REPLACE " " ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 reader)
  list(GET parts 2 extension)
  if(RIDGES_FUZZ)
    add_executable(fuzz_${name} fuzz_reader.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_reader.cpp replay_main.cpp)
    set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    if(EXISTS ${regressions})
      add_test(NAME fuzz_regressions_${name} COMMAND fuzz_${name} ${regressions})
      # Allocations above 3 GB fail (as a bad_alloc) instead of aborting under ASan.
      set_tests_properties(fuzz_regressions_${name} PROPERTIES LABELS fuzz TIMEOUT 300
        ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1:max_allocation_size_mb=3072")
    endif()
  endif()
  target_compile_definitions(fuzz_${name} PRIVATE RIDGES_FUZZ_READER="${reader}"
    RIDGES_FUZZ_EXTENSION="${extension}")
  target_link_libraries(fuzz_${name} PRIVATE ridges_readers ridges_vdb_impl ridges_warnings)
endforeach()
