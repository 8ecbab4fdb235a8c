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

# The poller's threads (its own, the fake server's, callers of status() and
# request_write()) under ThreadSanitizer.
set(modbus_sources config.cpp decode.cpp health.cpp modbus_source.cpp register_map.cpp write_log.cpp
  detail/client.cpp)
list(TRANSFORM modbus_sources PREPEND ${PROJECT_SOURCE_DIR}/adapters/modbus/)
fovea_add_tsan_test(modbus_tsan_tests
  SOURCES poller_test.cpp fake_server.cpp ${modbus_sources} ${PROJECT_SOURCE_DIR}/adapters/source_status.cpp
    ${PROJECT_SOURCE_DIR}/models/quality.cpp ${PROJECT_SOURCE_DIR}/models/diagnostic.cpp
  LIBS fmt::fmt PkgConfig::LIBMODBUS)

# make bench: polls/s and latency on loopback TCP against pymodbus' client (results.tsv).
fovea_add_bench(modbus_bench SOURCES modbus_bench.cpp LIBS fovea::adapters PkgConfig::LIBMODBUS fmt::fmt)
if(TARGET modbus_bench)
  target_compile_definitions(modbus_bench PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
