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
    fake_server.cpp
  LIBS fovea::engine
  TIMEOUT 600)
target_compile_definitions(modbus_tests PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
