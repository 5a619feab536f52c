# Benchmarks print figures; they are not tests. Run: build/bin/bench_monge_jet [points]
add_executable(bench_monge_jet bench_monge_jet.cpp)
target_link_libraries(bench_monge_jet PRIVATE ridges_surface ridges_warnings)
add_executable(bench_extract bench_extract.cpp)
target_link_libraries(bench_extract PRIVATE ridges_extract ridges_warnings)
