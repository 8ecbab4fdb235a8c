# One test executable per module; `make test` runs every test that is not a benchmark
# (ctest -LE bench); `make bench` runs the ones labelled bench.
find_package(GTest REQUIRED)

# The unit tests of the libraries below the engine (label "core", target core_tests):
# the model and its rings, layouts and the scene, the CAN parsers (DBC, candump, ASC,
# TRC, BLF, MDF4), decoding, the log index and recorder, sample logs, the sources' status.
# CI (.ci/run) builds and runs these under AddressSanitizer + UndefinedBehaviorSanitizer
# in build-asan; `make sanitize` runs the whole suite so. Everything on fovea::engine
# (alarms, DOI, the project loader) and on Qt is left to `make sanitize`: with UBSan
# every translation unit compiles several times slower, and the engine's 55 alone would
# take CI past its budget on a fresh machine.
set(FOVEA_CORE_TESTS models_tests layouts_tests can_tests sample_log_tests sim_tests
  pacer_tests source_status_tests)
add_custom_target(core_tests)

# Sanitizer reports stop the test with a stack trace; leaks count as errors.
set(FOVEA_SANITIZER_ENV "")
if(FOVEA_SANITIZE MATCHES "address|undefined")
  string(CONCAT FOVEA_SANITIZER_ENV
    ";ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
    ";UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()

# fovea_add_test(NAME SOURCES a.cpp ... LIBS fovea::x ... [LABELS l ...] [TIMEOUT s])
function(fovea_add_test name)
  cmake_parse_arguments(arg "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(name IN_LIST FOVEA_CORE_TESTS)
    list(APPEND arg_LABELS core)
    add_dependencies(core_tests ${name})
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/support/, project headers
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  fovea_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "FOVEA_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;QT_QPA_PLATFORM=offscreen;FOVEA_CHECK_WRITER=1${FOVEA_SANITIZER_ENV}"
    TIMEOUT ${arg_TIMEOUT}$<$<NOT:$<BOOL:${arg_TIMEOUT}>>:300>)
  if(arg_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${arg_LABELS}")
  endif()
endfunction()

# A test built with ThreadSanitizer whatever FOVEA_SANITIZE says, so `make test` always
# checks the lock-free paths for data races. Only for code that is header-only or
# listed in SOURCES (sanitized and unsanitized objects must not mix).
function(fovea_add_tsan_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_features(${name} PRIVATE cxx_std_20)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror -Wno-missing-field-initializers -fsanitize=thread -g -O1)
  target_link_options(${name} PRIVATE -fsanitize=thread)
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66;FOVEA_CHECK_WRITER=1" TIMEOUT 300)
endfunction()

# Benchmarks: fovea_add_bench(NAME SOURCES ... LIBS ...) builds a Google Benchmark
# executable linked with fovea_bench_main (tests/bench/bench.h) and registers it as a
# ctest test labelled "bench", which `make bench` runs and `make test` skips.
function(fovea_add_bench name)
  if(NOT FOVEA_BUILD_BENCH)
    return()
  endif()
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE fovea_bench_main ${arg_LIBS})
  fovea_target_defaults(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.2)
  set_tests_properties(${name} PROPERTIES LABELS bench TIMEOUT 1800
    ENVIRONMENT "FOVEA_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;QT_QPA_PLATFORM=offscreen")
endfunction()
if(FOVEA_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The tree is formatted with the repository's .clang-format (make format fixes it).
add_test(NAME format_check COMMAND bash ${PROJECT_SOURCE_DIR}/tests/format_check.sh)

# One folder per module under test.
add_subdirectory(support)
add_subdirectory(models)
add_subdirectory(runtime)
add_subdirectory(adapters)
add_subdirectory(can)
add_subdirectory(modbus)
add_subdirectory(sparkplug)
add_subdirectory(alarms)
add_subdirectory(instruments)
add_subdirectory(layouts)
add_subdirectory(volume)
add_subdirectory(sdof)
add_subdirectory(explore)
add_subdirectory(app)
add_subdirectory(board)
add_subdirectory(authoring)
add_subdirectory(security)
add_subdirectory(soak)

# Every parser of untrusted input under libFuzzer (clang, a separate build in the build
# folder, tests/fuzz): a fixed number of executions per harness with a fixed seed, so the
# run repeats; `make fuzz` runs them for at least 1 M executions each.
add_test(NAME fuzz_quick COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh quick ${PROJECT_BINARY_DIR}/fuzz)
set_tests_properties(fuzz_quick PROPERTIES LABELS fuzz TIMEOUT 900)
