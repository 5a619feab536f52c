# Benchmarks print figures; they are not tests. Run: build/bin/bench_monge_jet [points]
add_executable(bench_monge_jet bench_monge_jet.cpp)
target_link_libraries(bench_monge_jet PRIVATE ridges_surface ridges_warnings)
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE ridges_extract ridges_warnings)
add_executable(bench_meshed_ellipsoid meshed_ellipsoid.cpp)
target_include_directories(bench_meshed_ellipsoid PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_meshed_ellipsoid PRIVATE ridges_readers ridges_extract
  OpenVDB::openvdb ridges_warnings)
add_executable(bench_rotation_invariance rotation_invariance.cpp)
target_include_directories(bench_rotation_invariance PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(bench_rotation_invariance PRIVATE ridges_run ridges_warnings)
