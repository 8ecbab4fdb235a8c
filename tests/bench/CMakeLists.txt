# Benchmarks: `make bench` runs every test labelled "bench"; each appends its
# comparisons to build/bench/results.tsv.
find_package(benchmark REQUIRED)

add_library(fovea_bench_main STATIC bench_main.cpp)
target_link_libraries(fovea_bench_main PUBLIC benchmark::benchmark fmt::fmt)
target_include_directories(fovea_bench_main PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(fovea_bench_main PRIVATE
  FOVEA_BENCH_RESULTS_DEFAULT="${PROJECT_BINARY_DIR}/bench/results.tsv")
fovea_target_defaults(fovea_bench_main)

# fovea_add_bench(NAME SOURCES ... LIBS ...)
function(fovea_add_bench name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE fovea_bench_main ${arg_LIBS})
  fovea_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.2)
  set_tests_properties(${name} PROPERTIES LABELS bench TIMEOUT 1800)
endfunction()

fovea_add_bench(ring_bench SOURCES ring_bench.cpp LIBS fovea::models Boost::headers)
fovea_add_bench(engine_bench SOURCES engine_bench.cpp LIBS fovea::engine Boost::headers)
