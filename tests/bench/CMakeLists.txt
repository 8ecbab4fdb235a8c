# The shared benchmark main (results.tsv) and the foundation's own benchmarks.
find_package(benchmark REQUIRED)

add_library(fovea_bench_main STATIC bench_main.cpp)
target_link_libraries(fovea_bench_main PUBLIC benchmark::benchmark fmt::fmt)
target_include_directories(fovea_bench_main PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fovea_bench_main PRIVATE
  FOVEA_BENCH_RESULTS_DEFAULT="${PROJECT_BINARY_DIR}/bench/results.tsv")
fovea_target_defaults(fovea_bench_main)

fovea_add_bench(ring_bench SOURCES ring_bench.cpp LIBS fovea::models Boost::headers)
fovea_add_bench(engine_bench SOURCES engine_bench.cpp LIBS fovea::engine Boost::headers)
fovea_add_bench(late_bench SOURCES late_bench.cpp LIBS fovea::engine)
