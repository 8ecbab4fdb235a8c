# Modbus: register maps, decoding, quality logic, the poller against a fake server that
# lies, and against real peers (pymodbus server over TCP and an RTU pty pair made by
# socat, mbpoll cross-checking), the project loader's [[device]] errors, the CLI example.
fovea_add_test(modbus_tests
  SOURCES
    register_map_test.cpp
    decode_test.cpp
    health_test.cpp
    poller_test.cpp
    peers_test.cpp
    project_devices_test.cpp
    example_test.cpp
    fake_server.cpp
  LIBS fovea::engine
  TIMEOUT 600)
target_compile_definitions(modbus_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FOVEA_BIN="$<TARGET_FILE:fovea>")
add_dependencies(modbus_tests fovea)  # example_test.cpp runs the command line

# make bench: polls/s and latency on loopback TCP against pymodbus' client (results.tsv).
fovea_add_bench(modbus_bench SOURCES modbus_bench.cpp LIBS fovea::adapters PkgConfig::LIBMODBUS fmt::fmt)
if(TARGET modbus_bench)
  target_compile_definitions(modbus_bench PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
