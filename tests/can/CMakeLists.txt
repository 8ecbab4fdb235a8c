# CAN: DBC parser and decoder, candump and ASC logs, log replay (can-a); the SocketCAN
# source, recorder and vcan VM tests (can-b) add their lines below theirs.
fovea_add_test(can_tests
  SOURCES log_test.cpp dbc_test.cpp decoder_test.cpp sim_can_test.cpp log_source_test.cpp
  LIBS fovea::adapters)
target_include_directories(can_tests PRIVATE ${PROJECT_SOURCE_DIR})

# ---- can-b: SocketCAN source, bus state, recorder (host unit tests in can_tests) and the
# vcan tests in a throwaway VM (tests/can/vm, label "vm").
target_sources(can_tests PRIVATE bus_state_test.cpp recorder_test.cpp socketcan_source_test.cpp)

# ---- can-a: libFuzzer (clang, a separate build in the build folder) for a few seconds
# per harness: the DBC parser, the candump reader, the ASC reader.
add_test(NAME can_fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_BINARY_DIR}/can_fuzz 5)
set_tests_properties(can_fuzz PROPERTIES LABELS fuzz TIMEOUT 900)
fovea_add_bench(can_bench SOURCES can_bench.cpp LIBS fovea::adapters)
# `fovea decode`, `fovea sim`, `fovea check FILE.dbc` through the executable.
fovea_add_test(can_cli_tests SOURCES cli_can_test.cpp)
target_compile_definitions(can_cli_tests PRIVATE FOVEA_BIN="$<TARGET_FILE:fovea>" FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(can_cli_tests fovea)
